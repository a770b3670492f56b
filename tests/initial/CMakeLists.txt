cmaps_cc_test(NAME initial_laplacian_test SRCS laplacian_test.cc DEPS cmaps::initial)
