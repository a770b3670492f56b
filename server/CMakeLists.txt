# The gRPC server (build/bin/cmaps-server): cmaps::server holds the services over the
# core library; proto <-> core conversion lives here and nowhere in core.
cmaps_cc_library(
  NAME server
  PCH grpc
  INCLUDE_DIR ${CMAKE_CURRENT_SOURCE_DIR}
  HDRS auth.h bounded_summary.h build_job.h build_jobs.h build_upload.h build_watch.h cmaps_server.h
       collection_registry.h collection_store.h collections_service.h dense_map_cache.h
       grpc_status.h loaded_version.h map_request.h map_stream.h maps_service.h point_lookup.h
       refused.h server_options.h service_context.h stream_writer.h transfer_service.h
       worker_pool.h
  SRCS auth.cc bounded_summary.cc build_job.cc build_jobs.cc build_upload.cc build_watch.cc cmaps_server.cc
       collection_registry.cc collection_store.cc collections_service.cc
       dense_map_cache.cc grpc_status.cc loaded_version.cc map_request.cc map_stream.cc maps_service.cc
       point_lookup.cc server_options.cc transfer_service.cc worker_pool.cc
  DEPS cmaps::proto cmaps::proto_convert cmaps::pipeline cmaps::network cmaps::transfer
       gRPC::grpc++ gRPC::grpc++_reflection absl::flat_hash_map absl::flat_hash_set
       absl::status absl::statusor absl::strings absl::str_format OpenMP::OpenMP_CXX)

add_executable(cmaps-server main.cc)
target_link_libraries(cmaps-server PRIVATE cmaps::server absl::flags absl::flags_parse
                                           absl::flags_usage)
cmaps_target_defaults(cmaps-server)
