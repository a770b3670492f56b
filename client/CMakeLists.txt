# The `cmaps` command-line tool (build/bin/cmaps): a table of commands (commands.cc),
# one file per command, in the library cmaps::cli that the tests link, and main.cc.
# transfer/ and remote/: the attribute files and pictures of `cmaps transfer`, and the
# remote mode `cmaps --server ADDR <command>` (main.cc hands such command lines over).
# cmaps::command_line: the flag parser, shared with the bench drivers.
cmaps_cc_library(
  NAME command_line
  INCLUDE_DIR ${CMAKE_CURRENT_SOURCE_DIR}
  HDRS command_line.h
  SRCS command_line.cc
  DEPS absl::status absl::statusor absl::strings)

add_subdirectory(transfer)

cmaps_cc_library(
  NAME cli
  PCH eigen
  INCLUDE_DIR ${CMAKE_CURRENT_SOURCE_DIR}
  HDRS commands.h pair_list.h stderr_progress.h
  SRCS commands.cc pair_list.cc stderr_progress.cc
       build_command.cc build_stages_command.cc demo_command.cc export_command.cc
       stats_command.cc lookup_command.cc transfer_command.cc
  DEPS cmaps::command_line cmaps::pipeline cmaps::collection cmaps::cli_transfer
       absl::str_format)

add_subdirectory(remote)

add_executable(cmaps main.cc)
target_link_libraries(cmaps PRIVATE cmaps::cli cmaps::cli_remote)
cmaps_target_defaults(cmaps)
add_subdirectory(load)
