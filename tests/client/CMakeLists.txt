cmaps_cc_test(NAME client_command_line_test SRCS command_line_test.cc DEPS cmaps::cli)
cmaps_cc_test(NAME client_cli_test SRCS cli_test.cc DEPS cmaps::mesh cmaps::collection)
target_compile_definitions(client_cli_test PRIVATE CMAPS_BINARY="$<TARGET_FILE:cmaps>")
add_dependencies(client_cli_test cmaps)
