# tests for cmaps::eval
cmaps_cc_test(NAME eval_ground_truth_test SRCS ground_truth_test.cc
  DEPS cmaps::eval cmaps::testing)
cmaps_cc_test(NAME eval_side_labels_test SRCS side_labels_test.cc DEPS cmaps::eval)
cmaps_cc_test(NAME eval_map_evaluation_test SRCS map_evaluation_test.cc
  DEPS cmaps::eval cmaps::mesh)
cmaps_cc_test(NAME eval_error_summary_test SRCS error_summary_test.cc DEPS cmaps::eval)
cmaps_cc_test(NAME eval_curve_plot_test SRCS curve_plot_test.cc DEPS cmaps::eval)
