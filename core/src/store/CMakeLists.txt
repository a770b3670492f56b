# cmaps::store: the snapshot container, its streaming writer, and the encodings of shapes
# and the model graph.
cmaps_cc_library(
  NAME store
  PCH eigen
  HDRS
    cmaps/store/byte_io.h
    cmaps/store/model_graph_codec.h
    cmaps/store/shape_codec.h
    cmaps/store/snapshot_file.h
    cmaps/store/snapshot_writer.h
  SRCS snapshot_file.cc snapshot_writer.cc shape_codec.cc model_graph_codec.cc
  DEPS cmaps::base cmaps::shape cmaps::maps absl::status absl::statusor absl::strings)
