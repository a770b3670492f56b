# cmaps::proto: C++ code generated from proto/cmaps/v1/*.proto (messages and gRPC
# stubs), in a library of its own so that nothing else sees protoc's output rules.
# Declared with cmaps_cc_library's GENERATED mode: system include directory (the build
# tree's generated/), no project warnings on protoc's output.
# The Python stubs are generated from the same files by clients/python (grpc_tools).
set(CMAPS_PROTO_FILES
  ${CMAKE_CURRENT_SOURCE_DIR}/cmaps/v1/common.proto
  ${CMAKE_CURRENT_SOURCE_DIR}/cmaps/v1/collections.proto
  ${CMAKE_CURRENT_SOURCE_DIR}/cmaps/v1/maps.proto
  ${CMAKE_CURRENT_SOURCE_DIR}/cmaps/v1/transfer.proto)
set(CMAPS_PROTO_FILES ${CMAPS_PROTO_FILES} PARENT_SCOPE)
set(generated_dir ${CMAKE_CURRENT_BINARY_DIR}/generated)
file(MAKE_DIRECTORY ${generated_dir})

# cmaps_generate_protos(<out variable> <proto files>): the C++ sources of each file.
function(cmaps_generate_protos out_variable)
  set(sources)
  foreach(proto ${ARGN})
    file(RELATIVE_PATH relative ${CMAKE_CURRENT_SOURCE_DIR} ${proto})
    string(REGEX REPLACE "\\.proto$" "" out ${generated_dir}/${relative})
    list(APPEND sources ${out}.pb.cc ${out}.grpc.pb.cc)
    add_custom_command(
      OUTPUT ${out}.pb.cc ${out}.pb.h ${out}.grpc.pb.cc ${out}.grpc.pb.h
      COMMAND protobuf::protoc
        --proto_path=${CMAKE_CURRENT_SOURCE_DIR}
        --cpp_out=${generated_dir} --grpc_out=${generated_dir}
        --plugin=protoc-gen-grpc=$<TARGET_FILE:gRPC::grpc_cpp_plugin>
        ${proto}
      DEPENDS ${ARGN}
      COMMENT "protoc ${relative}"
      VERBATIM)
  endforeach()
  set(${out_variable} ${sources} PARENT_SCOPE)
endfunction()

cmaps_generate_protos(generated_sources ${CMAPS_PROTO_FILES})
cmaps_cc_library(
  NAME proto
  GENERATED
  INCLUDE_DIR ${generated_dir}
  SRCS ${generated_sources}
  DEPS protobuf::libprotobuf gRPC::grpc++)

# cmaps::health_proto: client stubs of grpc.health.v1 (Debian ships none), for tests,
# the load generator and other clients; the server uses gRPC's built-in service.
cmaps_generate_protos(health_sources ${CMAKE_CURRENT_SOURCE_DIR}/grpc/health/v1/health.proto)
cmaps_cc_library(
  NAME health_proto
  GENERATED
  INCLUDE_DIR ${generated_dir}
  SRCS ${health_sources}
  DEPS protobuf::libprotobuf gRPC::grpc++)

# cmaps::proto_convert: conversions between cmaps.v1 messages and core types that both
# the server and the remote CLI need (one copy; core stays free of protobuf).
cmaps_cc_library(
  NAME proto_convert
  PCH none
  INCLUDE_DIR ${CMAKE_CURRENT_SOURCE_DIR}
  HDRS convert/attribute_kind.h
  SRCS convert/attribute_kind.cc
  DEPS cmaps::proto cmaps::transfer absl::status absl::statusor absl::strings)
