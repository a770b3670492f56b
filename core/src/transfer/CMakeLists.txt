# cmaps::transfer: per-vertex attributes and their transfer through dense vertex maps.
cmaps_cc_library(NAME transfer SRCS attributes.cc DEPS absl::status absl::statusor absl::strings)
