# cmaps::cli_transfer: what the local and the remote `cmaps transfer` share: reading
# source attributes (PLY colours, OBJ UVs, CSV values), writing the target's, and the
# side-by-side picture (SVG, or PNG through zlib, which protobuf already needs).
find_package(ZLIB REQUIRED)
cmaps_cc_library(
  NAME cli_transfer
  INCLUDE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/..
  HDRS transfer/attribute_colors.h transfer/attribute_readers.h
       transfer/attribute_writers.h transfer/mesh_view.h transfer/picture.h
       transfer/png_writer.h transfer/transfer_flags.h transfer/transfer_outputs.h
  SRCS attribute_colors.cc attribute_writers.cc mesh_view.cc obj_uvs.cc picture.cc
       ply_colors.cc png_writer.cc source_attribute.cc transfer_flags.cc
       transfer_outputs.cc values_csv.cc
  DEPS cmaps::command_line cmaps::transfer cmaps::mesh cmaps::base Eigen3::Eigen
       absl::status absl::statusor absl::strings absl::str_format ZLIB::ZLIB)
