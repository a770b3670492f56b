# tests for cmaps::shape
cmaps_cc_test(NAME shape_geodesic_distance_test SRCS geodesic_distance_test.cc
  DEPS cmaps::shape OpenMP::OpenMP_CXX)
cmaps_cc_test(NAME shape_farthest_point_sampling_test SRCS farthest_point_sampling_test.cc
  DEPS cmaps::shape)
