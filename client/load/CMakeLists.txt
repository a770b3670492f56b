# cmaps-load (build/bin/cmaps-load): the service's load generator and correctness
# check, a C++ client on the gRPC callback API. Loopback only. The library
# cmaps::load_client holds everything but main, for tests.
cmaps_cc_library(
  NAME load_client
  PCH grpc
  INCLUDE_DIR ${CMAKE_CURRENT_SOURCE_DIR}
  HDRS collection_upload.h driver.h histogram.h load_options.h load_run.h
       lookup_checks.h loopback.h map_digests.h proc_stats.h reference.h report.h
       scenario.h scenario_stats.h scenarios.h server_process.h tls_credentials.h
  SRCS collection_upload.cc cycle_stats_scenario.cc driver.cc get_map_scenario.cc
       histogram.cc load_options.cc load_run.cc lookup_checks.cc lookup_scenario.cc
       loopback.cc map_digests.cc proc_stats.cc reference.cc report.cc scenario.cc
       scenario_stats.cc server_process.cc stream_lookup_scenario.cc
       tls_credentials.cc transfer_scenario.cc
  DEPS cmaps::base cmaps::proto cmaps::health_proto cmaps::command_line cmaps::pipeline
       cmaps::collection cmaps::maps cmaps::network gRPC::grpc++ absl::strings
       absl::str_format absl::flat_hash_map absl::status absl::statusor)

add_executable(cmaps-load main.cc)
target_link_libraries(cmaps-load PRIVATE cmaps::load_client absl::synchronization)
cmaps_target_defaults(cmaps-load)
add_dependencies(cmaps-load cmaps-server)  # --spawn-server runs it
