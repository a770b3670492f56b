cmaps_cc_library(NAME mesh
  SRCS triangle_mesh.cc off_writer.cc
  DEPS Eigen3::Eigen absl::status absl::statusor absl::strings OpenMeshCore)
