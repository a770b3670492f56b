# cmaps::mesh: triangle meshes, their loading (own strict readers; mesh_io.h says why not
# OpenMesh's, which tests/mesh uses as the reference) and validation.
cmaps_cc_library(
  NAME mesh
  HDRS
    cmaps/mesh/mesh_io.h
    cmaps/mesh/mesh_validation.h
    cmaps/mesh/off_writer.h
    cmaps/mesh/ply_properties.h
    cmaps/mesh/triangle_mesh.h
  SRCS
    triangle_mesh.cc
    off_writer.cc
    mesh_io.cc
    mesh_validation.cc
    ply_properties.cc
    internal/text_scanner.cc
    internal/mesh_builder.cc
    internal/file_checks.cc
    internal/off_reader.cc
    internal/ply_header.cc
    internal/ply_body.cc
    internal/ply_reader.cc
    internal/obj_reader.cc
    internal/stl_reader.cc
  DEPS cmaps::base Eigen3::Eigen absl::status absl::statusor absl::strings absl::str_format
    absl::span absl::flat_hash_map)
