cmaps_cc_test(NAME store_snapshot_file_test SRCS snapshot_file_test.cc
              DEPS cmaps::store cmaps::testing cmaps::largest_allocation)
cmaps_cc_test(NAME store_snapshot_writer_test SRCS snapshot_writer_test.cc
              DEPS cmaps::store cmaps::testing cmaps::largest_allocation)
cmaps_cc_test(NAME store_shape_codec_test SRCS shape_codec_test.cc DEPS cmaps::store)
cmaps_cc_test(NAME store_model_graph_codec_test SRCS model_graph_codec_test.cc DEPS cmaps::store)
