# tests for cmaps::base
cmaps_cc_test(NAME base_atomic_file_test SRCS atomic_file_test.cc DEPS cmaps::base)
cmaps_cc_test(NAME base_file_error_test SRCS file_error_test.cc DEPS cmaps::base)
cmaps_cc_test(NAME base_message_quote_test SRCS message_quote_test.cc DEPS cmaps::base)
cmaps_cc_test(NAME base_output_paths_test SRCS output_paths_test.cc
  DEPS cmaps::base cmaps::testing)
cmaps_cc_test(NAME base_shape_name_test SRCS shape_name_test.cc DEPS cmaps::base)
cmaps_cc_test(NAME base_input_file_test SRCS input_file_test.cc DEPS cmaps::base cmaps::testing)
cmaps_cc_test(NAME base_line_reader_test SRCS line_reader_test.cc DEPS cmaps::base)
cmaps_cc_test(NAME base_random_subset_test SRCS random_subset_test.cc DEPS cmaps::base)
