# The service against a real server on loopback. One process for the whole suite (the
# suite builds its collection once): registered as one ctest test, not per case.
add_executable(server_test server_test.cc server_fixture.cc test_collection.cc)
target_link_libraries(server_test PRIVATE cmaps::server cmaps::health_proto cmaps::collection
                                          cmaps::maps GTest::gmock GTest::gtest_main)
target_include_directories(server_test PRIVATE ${PROJECT_SOURCE_DIR}/tests)
set_target_properties(server_test PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
cmaps_target_defaults(server_test)
add_test(NAME server_test COMMAND server_test)
set_tests_properties(server_test PROPERTIES TIMEOUT 600)

# The server binary as a process: signals, kill -9, restart.
add_executable(server_process_test process_test.cc server_child.cc server_fixture.cc
               test_collection.cc)
target_link_libraries(server_process_test PRIVATE cmaps::server cmaps::health_proto
                      cmaps::collection cmaps::maps GTest::gmock GTest::gtest_main)
target_include_directories(server_process_test PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_compile_definitions(server_process_test PRIVATE
  CMAPS_SERVER_BINARY="$<TARGET_FILE:cmaps-server>")
set_target_properties(server_process_test PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
add_dependencies(server_process_test cmaps-server)
cmaps_target_defaults(server_process_test)
add_test(NAME server_process_test COMMAND server_process_test)
set_tests_properties(server_process_test PROPERTIES TIMEOUT 600)

cmaps_cc_test(NAME attribute_kind_test SRCS attribute_kind_test.cc
  DEPS cmaps::proto_convert)
cmaps_cc_test(NAME map_chunk_test SRCS map_chunk_test.cc DEPS cmaps::server)
cmaps_cc_test(NAME bounded_summary_test SRCS bounded_summary_test.cc DEPS cmaps::server)
cmaps_cc_test(NAME server_build_jobs_test SRCS build_jobs_test.cc DEPS cmaps::server)
cmaps_cc_test(NAME server_auth_test SRCS auth_test.cc DEPS cmaps::server cmaps::testing)
