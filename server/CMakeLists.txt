# The gRPC server (build/bin/cmaps-server): cmaps::server holds the services over the
# core library; proto <-> core conversion lives here and nowhere in core.
add_library(cmaps_server STATIC
  auth.cc build_job.cc build_jobs.cc build_upload.cc build_watch.cc cmaps_server.cc
  collection_registry.cc collection_store.cc collections_service.cc dense_map_cache.cc
  grpc_status.cc loaded_version.cc map_stream.cc maps_service.cc point_lookup.cc
  server_options.cc transfer_service.cc worker_pool.cc)
add_library(cmaps::server ALIAS cmaps_server)
target_include_directories(cmaps_server PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cmaps_server PUBLIC
  cmaps::proto cmaps::proto_convert cmaps::pipeline cmaps::network cmaps::transfer
  gRPC::grpc++ gRPC::grpc++_reflection absl::flat_hash_map absl::flat_hash_set
  absl::status absl::statusor absl::strings absl::str_format OpenMP::OpenMP_CXX)
cmaps_target_defaults(cmaps_server)

add_executable(cmaps-server main.cc)
target_link_libraries(cmaps-server PRIVATE cmaps_server absl::flags absl::flags_parse
                                           absl::flags_usage)
cmaps_target_defaults(cmaps-server)
