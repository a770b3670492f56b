cmaps_cc_test(NAME pipeline_shape_files_test SRCS shape_files_test.cc DEPS cmaps::pipeline)
cmaps_cc_test(NAME pipeline_build_pipeline_test SRCS build_pipeline_test.cc DEPS cmaps::testing cmaps::pipeline)
cmaps_cc_test(NAME pipeline_dense_maps_test SRCS dense_maps_test.cc DEPS cmaps::pipeline cmaps::collection)
cmaps_cc_test(NAME pipeline_dense_data_codec_test SRCS dense_data_codec_test.cc
  DEPS cmaps::testing cmaps::pipeline)
cmaps_cc_test(NAME pipeline_consistent_maps_test SRCS consistent_maps_test.cc DEPS cmaps::testing cmaps::pipeline)
cmaps_cc_test(NAME pipeline_spectrum_codec_test SRCS spectrum_codec_test.cc
  DEPS cmaps::testing cmaps::pipeline)
cmaps_cc_test(NAME pipeline_shared_cache_test SRCS shared_cache_test.cc DEPS cmaps::pipeline)
cmaps_cc_test(NAME pipeline_guided_initial_maps_test SRCS guided_initial_maps_test.cc
  DEPS cmaps::testing cmaps::pipeline)
