# cmaps::transfer: per-vertex attributes and their transfer through dense vertex maps.
cmaps_cc_library(
  NAME transfer
  HDRS cmaps/transfer/attributes.h
  SRCS attributes.cc
  DEPS cmaps::base absl::status absl::statusor absl::strings)
