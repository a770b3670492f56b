# cmaps::pipeline: the whole build job (load .. index) and its snapshot, as library calls.
cmaps_cc_library(NAME pipeline
  SRCS shape_files.cc build_pipeline.cc snapshot_conversion.cc consistent_maps.cc summary_json.cc
       collection_evaluation.cc dense_maps.cc
  DEPS cmaps::base cmaps::mesh cmaps::shape cmaps::maps cmaps::eval cmaps::sync cmaps::network cmaps::initial cmaps::store
       absl::str_format OpenMP::OpenMP_CXX)
