# tests for cmaps::base
cmaps_cc_test(NAME base_atomic_file_test SRCS atomic_file_test.cc DEPS cmaps::base)
cmaps_cc_test(NAME base_file_error_test SRCS file_error_test.cc DEPS cmaps::base)
