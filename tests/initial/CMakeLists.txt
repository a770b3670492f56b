cmaps_cc_test(NAME initial_laplacian_test SRCS laplacian_test.cc DEPS cmaps::testing cmaps::initial)
cmaps_cc_test(NAME initial_pairwise_matcher_test SRCS pairwise_matcher_test.cc
  DEPS cmaps::testing cmaps::initial)
cmaps_cc_test(NAME initial_initial_maps_test SRCS initial_maps_test.cc DEPS cmaps::testing cmaps::initial)
cmaps_cc_test(NAME initial_dense_map_test SRCS dense_map_test.cc DEPS cmaps::testing cmaps::initial)
cmaps_cc_test(NAME initial_nearest_rows_test SRCS nearest_rows_test.cc
  DEPS cmaps::testing cmaps::initial)
cmaps_cc_test(NAME initial_dense_shape_data_test SRCS dense_shape_data_test.cc
  DEPS cmaps::testing cmaps::initial)
cmaps_cc_test(NAME initial_functional_map_test SRCS functional_map_test.cc DEPS cmaps::initial)
cmaps_cc_test(NAME initial_pruned_nearest_rows_test SRCS pruned_nearest_rows_test.cc
  DEPS cmaps::testing cmaps::initial)
cmaps_cc_test(NAME initial_map_orientation_test SRCS map_orientation_test.cc
  DEPS cmaps::testing cmaps::initial)
cmaps_cc_test(NAME initial_extremities_test SRCS extremities_test.cc DEPS cmaps::initial)
cmaps_cc_test(NAME initial_candidate_selection_test SRCS candidate_selection_test.cc
  DEPS cmaps::initial)
cmaps_cc_test(NAME initial_extremity_matcher_test SRCS extremity_matcher_test.cc
  DEPS cmaps::initial cmaps::collection)
