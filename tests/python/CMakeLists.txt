# The Python client (clients/python) against a real cmaps-server on loopback: one
# unittest process, one ctest test. It skips (exit 77) when Debian's python3-grpcio /
# -grpc-tools / -protobuf are missing (the stubs are then not generated either).

# Writes a small generated collection and ground-truth initial maps for the test.
add_executable(python_test_collection make_test_collection.cc)
target_link_libraries(python_test_collection PRIVATE cmaps::collection cmaps::maps)
set_target_properties(python_test_collection PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
cmaps_target_defaults(python_test_collection)

if(EXISTS ${CMAPS_PYTHON3})
  set(python_command ${CMAPS_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/test_client.py -v)
else()
  set(python_command sh -c "echo '${CMAPS_PYTHON3} not found: skipped'; exit 77")
endif()
add_test(NAME python_client_test COMMAND ${python_command})
set_tests_properties(python_client_test PROPERTIES
  SKIP_RETURN_CODE 77
  TIMEOUT 300
  ENVIRONMENT
    "PYTHONDONTWRITEBYTECODE=1;PYTHONPATH=${CMAPS_PYTHON_OUT}:${PROJECT_SOURCE_DIR}/clients/python;CMAPS_SERVER_BINARY=$<TARGET_FILE:cmaps-server>;CMAPS_CLI_BINARY=$<TARGET_FILE:cmaps>;CMAPS_TEST_COLLECTION_BINARY=$<TARGET_FILE:python_test_collection>;CMAPS_PYTHON_STUBS=${CMAPS_PYTHON_OUT}")
