# cmaps::collection: the default collection (generated figures with ground truth).
cmaps_cc_library(
  NAME collection
  PCH eigen
  HDRS
    cmaps/collection/default_collection.h
  SRCS
    default_collection.cc
    internal/figure.cc
    internal/icosphere.cc
    internal/pose.cc
    internal/random.cc
    internal/sphere_remesher.cc
  DEPS cmaps::mesh cmaps::eval Eigen3::Eigen absl::status absl::statusor absl::strings
       absl::str_format OpenMP::OpenMP_CXX)
