# Small helpers so that every target is declared the same way (after Abseil's
# CMake/AbseilHelpers.cmake): a library always gets an alias cmaps::<name>, warnings
# and sanitizers are per-target options, never global flags.

function(cmaps_target_defaults target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wno-unused-parameter)
  if(CMAPS_SANITIZE)
    target_compile_options(${target} PRIVATE -fsanitize=address,undefined -fno-omit-frame-pointer)
    target_link_options(${target} PRIVATE -fsanitize=address,undefined)
  endif()
endfunction()

# cmaps_cc_library(NAME n SRCS ... DEPS ...) -> target cmaps_n, alias cmaps::n.
function(cmaps_cc_library)
  cmake_parse_arguments(CC "" "NAME" "SRCS;DEPS" ${ARGN})
  set(target cmaps_${CC_NAME})
  add_library(${target} STATIC ${CC_SRCS})
  add_library(cmaps::${CC_NAME} ALIAS ${target})
  target_include_directories(${target} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/core/include>
    PRIVATE ${PROJECT_SOURCE_DIR}/core/src)
  target_link_libraries(${target} PUBLIC ${CC_DEPS})
  set_target_properties(${target} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  cmaps_target_defaults(${target})
endfunction()

# cmaps_cc_test(NAME n SRCS ... DEPS ...): one GoogleTest binary, tests discovered.
function(cmaps_cc_test)
  cmake_parse_arguments(CC "" "NAME" "SRCS;DEPS" ${ARGN})
  add_executable(${CC_NAME} ${CC_SRCS})
  target_link_libraries(${CC_NAME} PRIVATE ${CC_DEPS} GTest::gmock GTest::gtest_main)
  target_include_directories(${CC_NAME} PRIVATE ${PROJECT_SOURCE_DIR}/tests ${PROJECT_SOURCE_DIR}/core/src)
  target_compile_definitions(${CC_NAME} PRIVATE
    CMAPS_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
  set_target_properties(${CC_NAME} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  cmaps_target_defaults(${CC_NAME})
  gtest_discover_tests(${CC_NAME} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

# cmaps_cc_bench(NAME n SRCS ... DEPS ...): a Google Benchmark binary in build/bench.
function(cmaps_cc_bench)
  cmake_parse_arguments(CC "" "NAME" "SRCS;DEPS" ${ARGN})
  add_executable(${CC_NAME} ${CC_SRCS})
  target_link_libraries(${CC_NAME} PRIVATE ${CC_DEPS})
  target_compile_definitions(${CC_NAME} PRIVATE
    CMAPS_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
  set_target_properties(${CC_NAME} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
  cmaps_target_defaults(${CC_NAME})
endfunction()
