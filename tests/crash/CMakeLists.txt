# SIGKILL of the real `cmaps` binary while it writes (build and export), and of
# cmaps-server during builds over RPC: the output is the old file or the new one, never
# a part, and no temporary outlives the next successful run (crash_consistency_test.cc).
# The server's child-process and RPC helpers are tests/server's, compiled in.
cmaps_cc_test(NAME crash_consistency_test
  SRCS crash_consistency_test.cc ${PROJECT_SOURCE_DIR}/tests/client/tiny_collection.cc
       ${PROJECT_SOURCE_DIR}/tests/server/server_child.cc
       ${PROJECT_SOURCE_DIR}/tests/server/server_fixture.cc
       ${PROJECT_SOURCE_DIR}/tests/server/test_collection.cc
  DEPS cmaps::mesh cmaps::collection cmaps::maps cmaps::server cmaps::health_proto)
target_include_directories(crash_consistency_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/server)
target_compile_definitions(crash_consistency_test PRIVATE CMAPS_BINARY="$<TARGET_FILE:cmaps>"
  CMAPS_SERVER_BINARY="$<TARGET_FILE:cmaps-server>")
add_dependencies(crash_consistency_test cmaps cmaps-server)
