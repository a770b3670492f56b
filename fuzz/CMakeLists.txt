# Fuzz targets of every reader of untrusted bytes (docs/FUZZING.md). Each <name>_fuzzer.cc
# defines LLVMFuzzerTestOneInput and is built one of two ways:
#  - CMAPS_FUZZ=ON (clang only): the libFuzzer binary build/fuzz/<name>_fuzzer, which
#    .ci/fuzz runs for a fixed time from the seed corpus;
#  - otherwise (any compiler): fuzz_<name>_replay, the same code with replay_main.cc, which
#    ctest runs once over the seed corpus and fuzz/regressions/<name>/ (the minimised
#    inputs of past findings), so the normal test command replays them.
# The seeds are written by cmaps_fuzz_seeds (make_seeds.cc) into build/fuzz/seeds/.
cmaps_cc_library(
  NAME fuzz_support
  PCH eigen
  INCLUDE_DIR ${CMAKE_CURRENT_SOURCE_DIR}
  HDRS fuzz_shapes.h with_valid_checksums.h
  SRCS fuzz_shapes.cc with_valid_checksums.cc
  DEPS cmaps::shape cmaps::store cmaps::maps)

# The served version of the request fuzzer (fuzz_version.h).
cmaps_cc_library(
  NAME fuzz_server_support
  PCH grpc
  INCLUDE_DIR ${CMAKE_CURRENT_SOURCE_DIR}
  HDRS fuzz_version.h
  SRCS fuzz_version.cc
  DEPS cmaps::fuzz_support cmaps::server cmaps::pipeline)

# name -> sources and libraries; the four mesh targets share mesh_fuzzer.cc.
set(cmaps_fuzz_targets mesh_off mesh_obj mesh_ply mesh_stl initial_map_csv ground_truth
    snapshot snapshot_sections shape_codec model_graph_codec network_codec pair_list
    server_requests)
set(seeds_dir ${CMAKE_CURRENT_BINARY_DIR}/seeds)

add_executable(cmaps_fuzz_seeds make_seeds.cc)
target_link_libraries(cmaps_fuzz_seeds PRIVATE cmaps::fuzz_support
                      cmaps::fuzz_server_support cmaps::testing cmaps::pipeline
                      cmaps::maps cmaps::mesh cmaps::cli)
cmaps_target_defaults(cmaps_fuzz_seeds)
set_target_properties(cmaps_fuzz_seeds PROPERTIES RUNTIME_OUTPUT_DIRECTORY
                      ${CMAKE_CURRENT_BINARY_DIR})
add_test(NAME fuzz_seeds COMMAND cmaps_fuzz_seeds ${seeds_dir})
set_tests_properties(fuzz_seeds PROPERTIES FIXTURES_SETUP fuzz_seeds TIMEOUT 300)

foreach(name ${cmaps_fuzz_targets})
  if(name MATCHES "^mesh_(.*)$")
    set(sources mesh_fuzzer.cc)
    set(deps cmaps::mesh)
    set(defines CMAPS_FUZZ_MESH_FILE="fuzz.${CMAKE_MATCH_1}")
  else()
    set(sources ${name}_fuzzer.cc)
    set(defines)
    if(name STREQUAL "initial_map_csv")
      set(deps cmaps::fuzz_support cmaps::maps)
    elseif(name STREQUAL "ground_truth")
      set(deps cmaps::eval)
    elseif(name STREQUAL "shape_codec")
      set(deps cmaps::store)
    elseif(name STREQUAL "model_graph_codec")
      set(deps cmaps::fuzz_support cmaps::store)
    elseif(name STREQUAL "network_codec")
      set(deps cmaps::fuzz_support cmaps::network)
    elseif(name STREQUAL "pair_list")
      set(deps cmaps::cli)
    elseif(name STREQUAL "server_requests")
      set(deps cmaps::fuzz_server_support)
    else()  # the snapshot's sections are decoded by FromSnapshot
      set(deps cmaps::fuzz_support cmaps::pipeline)
    endif()
  endif()
  if(CMAPS_FUZZ)
    set(target ${name}_fuzzer)
    add_executable(${target} ${sources})
    target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  else()
    set(target fuzz_${name}_replay)
    add_executable(${target} ${sources} replay_main.cc)
    add_test(NAME fuzz_replay_${name}
             COMMAND ${target} ${seeds_dir}/${name}
                     ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
    set_tests_properties(fuzz_replay_${name} PROPERTIES FIXTURES_REQUIRED fuzz_seeds
                         TIMEOUT 120)
  endif()
  target_link_libraries(${target} PRIVATE ${deps})
  target_compile_definitions(${target} PRIVATE ${defines})
  cmaps_target_defaults(${target})
  set_target_properties(${target} PROPERTIES RUNTIME_OUTPUT_DIRECTORY
                        ${CMAKE_CURRENT_BINARY_DIR})
endforeach()

# Everything .ci/fuzz builds: the seed writer and every libFuzzer binary.
if(CMAPS_FUZZ)
  list(TRANSFORM cmaps_fuzz_targets APPEND _fuzzer OUTPUT_VARIABLE fuzzers)
  add_custom_target(cmaps_fuzz DEPENDS cmaps_fuzz_seeds ${fuzzers})
endif()
