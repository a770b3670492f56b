# Unit tests mirror core/ paths: tests/<area>/<file>_test.cc; shared helpers in
# tests/testing (cmaps::testing).
add_subdirectory(testing)
add_subdirectory(base)
add_subdirectory(mesh)
add_subdirectory(shape)
add_subdirectory(collection)
add_subdirectory(eval)
add_subdirectory(store)
add_subdirectory(maps)
add_subdirectory(sync)
add_subdirectory(network)
add_subdirectory(initial)
add_subdirectory(pipeline)
add_subdirectory(client)
add_subdirectory(crash)
add_subdirectory(server)

# Every Options struct of core: defaults validate, and none is left out (the test reads
# core/include).
cmaps_cc_test(NAME options_test SRCS options_test.cc DEPS cmaps::pipeline cmaps::collection)
target_compile_definitions(options_test PRIVATE CMAPS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_subdirectory(python)
add_subdirectory(load)
add_subdirectory(deploy)
add_subdirectory(tools)
