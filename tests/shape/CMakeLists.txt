# tests for cmaps::shape
cmaps_cc_test(NAME shape_geodesic_distance_test SRCS geodesic_distance_test.cc
  DEPS cmaps::testing cmaps::shape OpenMP::OpenMP_CXX)
cmaps_cc_test(NAME shape_farthest_point_sampling_test SRCS farthest_point_sampling_test.cc
  DEPS cmaps::testing cmaps::shape)
cmaps_cc_test(NAME shape_shape_test SRCS shape_test.cc
  DEPS cmaps::testing cmaps::shape cmaps::mesh OpenMP::OpenMP_CXX)
cmaps_cc_test(NAME shape_knn_graph_test SRCS knn_graph_test.cc DEPS cmaps::shape)
