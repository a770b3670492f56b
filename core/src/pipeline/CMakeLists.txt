# cmaps::pipeline: the whole build job (load .. index) and its snapshot, as library calls.
cmaps_cc_library(
  NAME pipeline
  PCH eigen
  HDRS
    cmaps/pipeline/build_pipeline.h
    cmaps/pipeline/build_stages.h
    cmaps/pipeline/collection_evaluation.h
    cmaps/pipeline/consistent_maps.h
    cmaps/pipeline/dense_data_codec.h
    cmaps/pipeline/dense_maps.h
    cmaps/pipeline/guided_initial_maps.h
    cmaps/pipeline/shape_files.h
    cmaps/pipeline/snapshot_conversion.h
    cmaps/pipeline/spectrum_codec.h
    cmaps/pipeline/summary_json.h
  SRCS shape_files.cc build_pipeline.cc snapshot_conversion.cc consistent_maps.cc summary_json.cc
       collection_evaluation.cc dense_maps.cc dense_data_codec.cc
       build_stages.cc spectrum_codec.cc guided_initial_maps.cc internal/work_dir.cc
  DEPS cmaps::base cmaps::mesh cmaps::shape cmaps::maps cmaps::eval cmaps::sync cmaps::network cmaps::initial cmaps::store
       absl::str_format OpenMP::OpenMP_CXX)
