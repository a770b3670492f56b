cmaps_cc_test(NAME pipeline_shape_files_test SRCS shape_files_test.cc DEPS cmaps::pipeline)
