# The `cmaps` command-line tool (build/bin/cmaps): one file per subcommand.
add_library(cmaps_cli STATIC command_line.cc messages.cc stderr_progress.cc
                             build_command.cc demo_command.cc export_command.cc
                             stats_command.cc lookup_command.cc)
target_include_directories(cmaps_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cmaps_cli PUBLIC cmaps::pipeline cmaps::collection)
cmaps_target_defaults(cmaps_cli)

add_executable(cmaps main.cc)
target_link_libraries(cmaps PRIVATE cmaps_cli)
cmaps_target_defaults(cmaps)
