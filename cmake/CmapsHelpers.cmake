# Small helpers so that every target is declared the same way (after Abseil's
# CMake/AbseilHelpers.cmake): a library always gets an alias cmaps::<name>, warnings
# and sanitizers are per-target options, never global flags.

# cmaps_target_sanitizers(target): the flags of CMAPS_SANITIZE (ASan + UBSan, every
# UBSan finding fatal so that a test fails on it) or CMAPS_TSAN. Applied to every target
# the project compiles, generated code included (the top-level CMakeLists.txt adds the
# proto libraries, which proto/ declares without helpers). Libraries from Debian stay
# uninstrumented: see docs/SANITIZERS.md for what that means for TSan.
function(cmaps_target_sanitizers target)
  if(CMAPS_FUZZ)
    # Coverage for libFuzzer in every target; the fuzz binaries add -fsanitize=fuzzer.
    target_compile_options(${target} PRIVATE -fsanitize=fuzzer-no-link)
    target_link_options(${target} PRIVATE -fsanitize=fuzzer-no-link)
  endif()
  if(CMAPS_SANITIZE)
    target_compile_options(${target} PRIVATE -fsanitize=address,undefined
                           -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
    target_link_options(${target} PRIVATE -fsanitize=address,undefined)
  elseif(CMAPS_TSAN)
    target_compile_options(${target} PRIVATE -fsanitize=thread -fno-omit-frame-pointer)
    target_link_options(${target} PRIVATE -fsanitize=thread)
    # Every program gets the happens-before edges of Abseil's locks and gRPC's
    # completions, which Debian builds without TSan (tools/tsan/). -rdynamic: their
    # definitions must be in the dynamic symbol table to interpose the libraries'.
    get_target_property(type ${target} TYPE)
    if(type STREQUAL "EXECUTABLE")
      target_sources(${target} PRIVATE ${PROJECT_SOURCE_DIR}/tools/tsan/absl_sync_annotations.cc
                                       ${PROJECT_SOURCE_DIR}/tools/tsan/grpc_completion_annotations.cc)
      target_link_libraries(${target} PRIVATE absl::synchronization ${CMAKE_DL_LIBS})
      target_link_options(${target} PRIVATE -rdynamic)
    endif()
  endif()
endfunction()

function(cmaps_target_defaults target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wno-unused-parameter)
  cmaps_target_sanitizers(${target})
endfunction()

# Precompiled headers (CMAPS_PCH): the headers that nearly every file of a library
# includes, parsed once per build instead of once per file (parsing is most of a file's
# compile time here: docs/RESULTS.md, "Quick start: what the first command costs").
# The first library that names a set compiles it; every later one reuses that file, so
# a set's users must be compiled with the same flags (GCC checks, warns through
# -Winvalid-pch and falls back to the plain headers on a mismatch). The sets, named by a
# library's PCH argument:
#   base  - the standard containers and Abseil's status and string headers, for
#           libraries built without OpenMP;
#   eigen - those and Eigen/Core, for libraries built with OpenMP (-fopenmp changes
#           what Eigen's headers declare);
#   grpc  - eigen's, gRPC's and the generated cmaps.v1 messages and stubs, for
#           libraries over gRPC (all built with OpenMP);
#   tests - eigen's and GoogleTest's, for the test binaries (cmaps_cc_test: all see
#           Eigen and are built with OpenMP, so that they can share one);
#   none  - no precompiled headers (a library of one file whose flags match no set).
set(CMAPS_PCH_base <algorithm> <cstdint> <memory> <string> <utility> <vector>
    <absl/status/status.h> <absl/status/statusor.h> <absl/strings/str_cat.h>
    <absl/strings/str_format.h> <absl/strings/string_view.h>)
set(CMAPS_PCH_eigen ${CMAPS_PCH_base} <Eigen/Core>)
set(CMAPS_PCH_grpc ${CMAPS_PCH_eigen} <grpcpp/grpcpp.h> <cmaps/v1/collections.grpc.pb.h>
    <cmaps/v1/maps.grpc.pb.h> <cmaps/v1/transfer.grpc.pb.h>)
set(CMAPS_PCH_tests ${CMAPS_PCH_eigen} <gmock/gmock.h> <gtest/gtest.h>)

# cmaps_target_pch(target set): target uses the precompiled headers of CMAPS_PCH_<set>.
function(cmaps_target_pch target set)
  if(NOT CMAPS_PCH OR set STREQUAL "none")
    return()
  endif()
  if(NOT DEFINED CMAPS_PCH_${set})
    message(FATAL_ERROR "${target}: no precompiled header set '${set}'")
  endif()
  get_property(owner GLOBAL PROPERTY CMAPS_PCH_OWNER_${set})
  if(owner)
    target_precompile_headers(${target} REUSE_FROM ${owner})
  else()
    target_precompile_headers(${target} PRIVATE ${CMAPS_PCH_${set}})
    set_property(GLOBAL PROPERTY CMAPS_PCH_OWNER_${set} ${target})
  endif()
endfunction()

# cmaps_cc_library(NAME n [HDRS ...] [SRCS ...] [DEPS ...] [INCLUDE_DIR dir] [GENERATED]
#                  [PCH base|eigen|grpc|none])
#   -> target cmaps_n, alias cmaps::n.
# HDRS are the library's public headers, written as they are included: relative to
# INCLUDE_DIR (default core/include, so `cmaps/base/progress.h`), which becomes the
# public include directory. Without SRCS the library is header-only (INTERFACE).
# Core libraries (the default INCLUDE_DIR) also see core/src privately, for internal/.
# GENERATED: code from a generator (protoc): its headers are included as system
# headers and it is compiled without the project's warnings.
# PCH: the precompiled header set (above; default base).
function(cmaps_cc_library)
  cmake_parse_arguments(CC "GENERATED" "NAME;INCLUDE_DIR;PCH" "HDRS;SRCS;DEPS" ${ARGN})
  set(target cmaps_${CC_NAME})
  set(include_dir ${PROJECT_SOURCE_DIR}/core/include)
  if(CC_INCLUDE_DIR)
    set(include_dir ${CC_INCLUDE_DIR})
  endif()
  set(headers)
  foreach(header ${CC_HDRS})
    cmake_path(ABSOLUTE_PATH header BASE_DIRECTORY ${include_dir})
    list(APPEND headers ${header})
  endforeach()
  set(system)
  if(CC_GENERATED)
    set(system SYSTEM)
  endif()
  if(CC_SRCS)
    set(scope PUBLIC)
    add_library(${target} STATIC ${CC_SRCS})
    set_target_properties(${target} PROPERTIES POSITION_INDEPENDENT_CODE ON)
    if(CC_GENERATED)
      cmaps_target_sanitizers(${target})
    else()
      cmaps_target_defaults(${target})
      if(NOT CC_PCH)
        set(CC_PCH base)
      endif()
      cmaps_target_pch(${target} ${CC_PCH})
    endif()
    if(NOT CC_INCLUDE_DIR)
      target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR}/core/src)
    endif()
  else()
    set(scope INTERFACE)
    add_library(${target} INTERFACE)
  endif()
  add_library(cmaps::${CC_NAME} ALIAS ${target})
  if(headers)
    target_sources(${target} ${scope} FILE_SET HEADERS BASE_DIRS ${include_dir}
                   FILES ${headers})
  endif()
  target_include_directories(${target} ${system} ${scope}
    $<BUILD_INTERFACE:${include_dir}>)
  target_link_libraries(${target} ${scope} ${CC_DEPS})
endfunction()

# cmaps_cc_test(NAME n SRCS ... DEPS ...): one GoogleTest binary, tests discovered.
function(cmaps_cc_test)
  cmake_parse_arguments(CC "" "NAME" "SRCS;DEPS" ${ARGN})
  add_executable(${CC_NAME} ${CC_SRCS})
  target_link_libraries(${CC_NAME} PRIVATE ${CC_DEPS} GTest::gmock GTest::gtest_main
                                            Eigen3::Eigen OpenMP::OpenMP_CXX)
  # -pthread in every test: gRPC's targets add it to the tests that use them, and clang
  # refuses a precompiled header built with other thread flags (GCC does not mind).
  target_compile_options(${CC_NAME} PRIVATE -pthread)
  target_include_directories(${CC_NAME} PRIVATE ${PROJECT_SOURCE_DIR}/tests ${PROJECT_SOURCE_DIR}/core/src)
  target_compile_definitions(${CC_NAME} PRIVATE
    CMAPS_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
  set_target_properties(${CC_NAME} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  cmaps_target_defaults(${CC_NAME})
  cmaps_target_pch(${CC_NAME} tests)
  # 600 s per test case; 3x under a sanitizer (the whole-suite ASan run on a loaded
  # machine had cases that finish in Release in 1-2 min run past 600 s).
  set(timeout 600)
  if(CMAPS_SANITIZE OR CMAPS_TSAN)
    set(timeout 1800)
  endif()
  gtest_discover_tests(${CC_NAME} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${timeout})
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
