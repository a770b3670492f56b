# deploy/ checked offline (no cluster, no container engine): the node tests of
# tests/deploy (cross_file.test.mjs, scripts.test.mjs) against the binaries built here
# (the image's library list is compared with ldd of these very binaries; the server is
# started with the Kubernetes ConfigMap's flags). Skipped (77) until
# `bash .ci/deploy-checks` has installed the pinned tools; .ci/run does that first.
add_test(NAME deploy_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_tests.sh)
set_tests_properties(deploy_test PROPERTIES
  SKIP_RETURN_CODE 77
  TIMEOUT 600
  ENVIRONMENT
    "CMAPS_SERVER_BINARY=$<TARGET_FILE:cmaps-server>;CMAPS_CLI_BINARY=$<TARGET_FILE:cmaps>;CMAPS_TEST_COLLECTION_BINARY=$<TARGET_FILE:python_test_collection>")
