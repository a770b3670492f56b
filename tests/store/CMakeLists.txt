cmaps_cc_test(NAME store_snapshot_file_test SRCS snapshot_file_test.cc DEPS cmaps::store)
