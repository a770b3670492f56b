# The `cmaps` command-line tool (build/bin/cmaps): one file per subcommand, in the
# library cmaps::cli (the tests link it), and main.cc.
cmaps_cc_library(
  NAME cli
  INCLUDE_DIR ${CMAKE_CURRENT_SOURCE_DIR}
  HDRS command_line.h commands.h stderr_progress.h
  SRCS command_line.cc messages.cc stderr_progress.cc
       build_command.cc demo_command.cc export_command.cc
       stats_command.cc lookup_command.cc
  DEPS cmaps::pipeline cmaps::collection)

add_executable(cmaps main.cc)
target_link_libraries(cmaps PRIVATE cmaps::cli)
cmaps_target_defaults(cmaps)
