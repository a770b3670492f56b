# cmaps::base: small helpers every area may use (status macros, atomic file writes,
# the progress interface, the status of a file that cannot be opened).
cmaps_cc_library(
  NAME base
  HDRS
    cmaps/base/atomic_file.h
    cmaps/base/file_error.h
    cmaps/base/progress.h
    cmaps/base/status_macros.h
  SRCS atomic_file.cc file_error.cc
  DEPS absl::status absl::strings)
