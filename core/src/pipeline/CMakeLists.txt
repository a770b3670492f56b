# cmaps::pipeline: the whole build job (load .. index) and its snapshot, as library calls.
cmaps_cc_library(NAME pipeline
  SRCS shape_files.cc build_pipeline.cc consistent_maps.cc summary_json.cc
  DEPS cmaps::mesh cmaps::shape cmaps::maps cmaps::sync cmaps::network cmaps::store
       absl::str_format OpenMP::OpenMP_CXX)
