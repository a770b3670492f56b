# tests for cmaps::mesh; soups and independent writers of every format come from
# tests/testing/mesh_files.h. OpenMeshCore: the independent reference reader for valid files.
foreach(test triangle_mesh off_writer mesh_io mesh_validation off_reader ply_reader
        ply_properties obj_reader stl_reader)
  cmaps_cc_test(NAME mesh_${test}_test SRCS ${test}_test.cc
    DEPS cmaps::mesh cmaps::testing OpenMeshCore)
endforeach()
target_link_libraries(mesh_mesh_io_test PRIVATE cmaps::largest_allocation)
target_link_libraries(mesh_ply_properties_test PRIVATE cmaps::largest_allocation)
