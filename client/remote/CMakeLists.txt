# cmaps::cli_remote: `cmaps --server ADDR <command>`, the CLI over the cmaps.v1 contract
# (RemoteClient over the generated stubs of cmaps::proto, one file per command).
cmaps_cc_library(
  NAME cli_remote
  PCH grpc
  INCLUDE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/..
  HDRS remote/cancel_on_interrupt.h remote/grpc_errors.h remote/remote_client.h
       remote/remote_command.h remote/remote_main.h
  SRCS cancel_on_interrupt.cc grpc_errors.cc remote_build.cc remote_client.cc
       remote_command.cc remote_export.cc remote_lookup.cc remote_main.cc
       remote_stats.cc remote_transfer.cc
  DEPS cmaps::cli cmaps::cli_transfer cmaps::proto cmaps::proto_convert cmaps::pipeline gRPC::grpc++
       absl::status absl::statusor absl::strings absl::str_format)
