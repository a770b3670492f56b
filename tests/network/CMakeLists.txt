# Tests for cmaps::network, one binary per source file.
cmaps_cc_test(NAME network_base_column_test SRCS base_column_test.cc DEPS cmaps::testing cmaps::network)
cmaps_cc_test(NAME network_seed_search_test SRCS seed_search_test.cc DEPS cmaps::testing cmaps::network)
cmaps_cc_test(NAME network_query_index_test SRCS query_index_test.cc DEPS cmaps::testing cmaps::network)
cmaps_cc_test(NAME network_edge_weights_test SRCS edge_weights_test.cc DEPS cmaps::testing cmaps::network)
cmaps_cc_test(NAME network_quality_test SRCS quality_test.cc DEPS cmaps::testing cmaps::network)
cmaps_cc_test(NAME network_network_test SRCS network_test.cc DEPS cmaps::testing cmaps::network)
cmaps_cc_test(NAME network_network_codec_test SRCS network_codec_test.cc
              DEPS cmaps::testing cmaps::largest_allocation cmaps::network)
cmaps_cc_test(NAME network_cycle_errors_test SRCS cycle_errors_test.cc DEPS cmaps::testing cmaps::network)
