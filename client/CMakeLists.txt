# The `cmaps` command-line tool (build/bin/cmaps): a table of commands (commands.cc),
# one file per command, in the library cmaps::cli that the tests link, and main.cc.
# cmaps::command_line: the flag parser, shared with the bench drivers.
cmaps_cc_library(
  NAME command_line
  INCLUDE_DIR ${CMAKE_CURRENT_SOURCE_DIR}
  HDRS command_line.h
  SRCS command_line.cc
  DEPS absl::status absl::statusor absl::strings)

cmaps_cc_library(
  NAME cli
  INCLUDE_DIR ${CMAKE_CURRENT_SOURCE_DIR}
  HDRS commands.h stderr_progress.h
  SRCS commands.cc stderr_progress.cc
       build_command.cc demo_command.cc export_command.cc
       stats_command.cc lookup_command.cc
  DEPS cmaps::command_line cmaps::pipeline cmaps::collection absl::str_format)

add_executable(cmaps main.cc)
target_link_libraries(cmaps PRIVATE cmaps::cli)
cmaps_target_defaults(cmaps)
