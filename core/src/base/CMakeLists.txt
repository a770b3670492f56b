# cmaps::base: small helpers every area may use (status macros, atomic file writes,
# the progress interface).
cmaps_cc_library(NAME base SRCS atomic_file.cc DEPS absl::status absl::strings)
