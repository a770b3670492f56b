cmaps_cc_test(NAME client_command_line_test SRCS command_line_test.cc DEPS cmaps::command_line)
cmaps_cc_test(NAME client_commands_test SRCS commands_test.cc DEPS cmaps::cli)
cmaps_cc_test(NAME client_pair_list_test SRCS pair_list_test.cc
  DEPS cmaps::cli cmaps::testing)
cmaps_cc_test(NAME client_cli_test SRCS cli_test.cc
  DEPS cmaps::mesh cmaps::collection cmaps::testing)
target_compile_definitions(client_cli_test PRIVATE CMAPS_BINARY="$<TARGET_FILE:cmaps>")
add_dependencies(client_cli_test cmaps)

# The remote CLI against a real cmaps-server started by the test (loopback only).
cmaps_cc_test(NAME client_remote_cli_test
  SRCS remote_cli_test.cc server_process.cc tiny_collection.cc
  DEPS cmaps::mesh cmaps::collection cmaps::maps cmaps::proto cmaps::testing gRPC::grpc++)
target_compile_definitions(client_remote_cli_test PRIVATE
  CMAPS_BINARY="$<TARGET_FILE:cmaps>" CMAPS_SERVER_BINARY="$<TARGET_FILE:cmaps-server>"
  CMAPS_LOAD_BINARY="$<TARGET_FILE:cmaps-load>")
add_dependencies(client_remote_cli_test cmaps cmaps-server cmaps-load)
cmaps_cc_test(NAME client_transfer_files_test SRCS transfer_files_test.cc
  DEPS cmaps::cli_transfer)

# Staged builds (--work-dir, --stage, --shard): each shard a separate process.
cmaps_cc_test(NAME client_build_stages_test SRCS build_stages_test.cc tiny_collection.cc
  DEPS cmaps::mesh cmaps::collection cmaps::maps cmaps::testing)
target_compile_definitions(client_build_stages_test PRIVATE CMAPS_BINARY="$<TARGET_FILE:cmaps>")
add_dependencies(client_build_stages_test cmaps)
