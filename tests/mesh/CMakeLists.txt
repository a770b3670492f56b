# tests for cmaps::mesh. mesh_files.cc: soups built in code and independent writers for
# every format. OpenMeshCore: the independent reference reader for valid files.
foreach(test triangle_mesh off_writer mesh_io mesh_validation off_reader ply_reader obj_reader
        stl_reader)
  cmaps_cc_test(NAME mesh_${test}_test SRCS ${test}_test.cc mesh_files.cc
    DEPS cmaps::mesh OpenMeshCore)
endforeach()
