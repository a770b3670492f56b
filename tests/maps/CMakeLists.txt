# Tests for cmaps::maps, one binary per source file (tests/maps/<file>_test.cc).
cmaps_cc_test(NAME maps_model_graph_test SRCS model_graph_test.cc DEPS cmaps::maps)
cmaps_cc_test(NAME maps_initial_map_csv_test SRCS initial_map_csv_test.cc
  DEPS cmaps::maps cmaps::testing)
cmaps_cc_test(NAME maps_pair_selection_test SRCS pair_selection_test.cc DEPS cmaps::maps)
cmaps_cc_test(NAME maps_corruption_test SRCS corruption_test.cc DEPS cmaps::maps)
cmaps_cc_test(NAME maps_synthetic_initial_maps_test SRCS synthetic_initial_maps_test.cc DEPS cmaps::maps)
cmaps_cc_test(NAME maps_map_cycle_scores_test SRCS map_cycle_scores_test.cc
  DEPS cmaps::testing cmaps::maps)
