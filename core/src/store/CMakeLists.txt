cmaps_cc_library(NAME store
  SRCS snapshot_file.cc
  DEPS absl::status absl::statusor absl::strings)
