# Tests for cmaps::network, one binary per source file.
cmaps_cc_test(NAME network_query_index_test SRCS query_index_test.cc DEPS cmaps::network)
