cmaps_cc_test(NAME initial_laplacian_test SRCS laplacian_test.cc DEPS cmaps::initial)
cmaps_cc_test(NAME initial_pairwise_matcher_test SRCS pairwise_matcher_test.cc
  DEPS cmaps::initial)
cmaps_cc_test(NAME initial_initial_maps_test SRCS initial_maps_test.cc DEPS cmaps::initial)
cmaps_cc_test(NAME initial_dense_map_test SRCS dense_map_test.cc DEPS cmaps::initial)
