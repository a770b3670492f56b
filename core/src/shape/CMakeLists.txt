# cmaps::shape: geodesics, farthest-point sampling, preprocessing of a shape, kNN graphs.
cmaps_cc_library(
  NAME shape
  PCH eigen
  HDRS
    cmaps/shape/farthest_point_sampling.h
    cmaps/shape/geodesic_distance.h
    cmaps/shape/knn_graph.h
    cmaps/shape/shape.h
  SRCS geodesic_distance.cc
       farthest_point_sampling.cc
       knn_graph.cc
       shape.cc
       internal/obtuse_split.cc
       internal/nearest_point.cc
  DEPS cmaps::mesh Eigen3::Eigen absl::status absl::statusor absl::strings
       absl::str_format OpenMP::OpenMP_CXX)
