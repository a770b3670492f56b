# cmaps::eval: ground truth I/O, map errors against it, summaries and curve plots.
cmaps_cc_library(
  NAME eval
  HDRS
    cmaps/eval/curve_plot.h
    cmaps/eval/error_summary.h
    cmaps/eval/ground_truth.h
    cmaps/eval/map_evaluation.h
    cmaps/eval/side_labels.h
  SRCS
    ground_truth.cc
    side_labels.cc
    map_evaluation.cc
    error_summary.cc
    curve_plot.cc
    internal/text_file.cc
  DEPS cmaps::base Eigen3::Eigen absl::status absl::statusor absl::strings absl::str_format
       absl::flat_hash_map)
