# SIGKILL of the real `cmaps` binary while it writes (build and export): the output is
# the old file or the new one, never a part (crash_consistency_test.cc).
cmaps_cc_test(NAME crash_consistency_test
  SRCS crash_consistency_test.cc ${PROJECT_SOURCE_DIR}/tests/client/tiny_collection.cc
  DEPS cmaps::mesh cmaps::collection cmaps::maps)
target_compile_definitions(crash_consistency_test PRIVATE CMAPS_BINARY="$<TARGET_FILE:cmaps>")
add_dependencies(crash_consistency_test cmaps)
