# cmaps::base: small helpers every area may use (status macros, atomic file writes and
# the checks of output paths, the progress interface, the status of a file that cannot
# be opened, opening input files that must be regular files, reading bounded lines,
# quoting user text in messages, the rule for shape names, seeded random subsets).
cmaps_cc_library(
  NAME base
  HDRS
    cmaps/base/atomic_file.h
    cmaps/base/file_error.h
    cmaps/base/input_file.h
    cmaps/base/line_reader.h
    cmaps/base/message_quote.h
    cmaps/base/output_paths.h
    cmaps/base/progress.h
    cmaps/base/random_subset.h
    cmaps/base/shape_name.h
    cmaps/base/status_macros.h
  SRCS atomic_file.cc file_error.cc input_file.cc line_reader.cc message_quote.cc
       output_paths.cc random_subset.cc shape_name.cc internal/temporary_files.cc
  DEPS absl::status absl::statusor absl::strings absl::str_format)
