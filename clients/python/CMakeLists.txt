# Python stubs of proto/cmaps/v1 for the Python client (clients/python/cmaps_client),
# generated at build time into build/python/ (never committed):
#   build/python/cmaps/v1/<stem>_pb2.py (+ .pyi)  messages, by protoc (/usr/bin/protoc,
#                                                  the version of python3-protobuf)
#   build/python/cmaps/v1/<stem>_pb2_grpc.py      stubs, by python3-grpc-tools
# Debian 12's grpc_tools (1.14) bundles an old protoc whose message code builds
# descriptors the deprecated way (DeprecationWarning under python3-protobuf 3.21's
# pure-Python backend, refused by protobuf >= 4), so it only writes the _pb2_grpc part.
# The interpreter is Debian's (the one that sees python3-grpcio / -grpc-tools /
# -protobuf), not whatever python3 comes first in PATH.
set(CMAPS_PYTHON3 /usr/bin/python3 CACHE FILEPATH
    "Python 3 with Debian's python3-grpcio, python3-grpc-tools and python3-protobuf")
set(CMAPS_PYTHON_OUT ${CMAKE_BINARY_DIR}/python)
set(CMAPS_PYTHON_OUT ${CMAPS_PYTHON_OUT} PARENT_SCOPE)

set(CMAPS_PYTHON_GRPC OFF)
if(EXISTS ${CMAPS_PYTHON3})
  execute_process(
    COMMAND ${CMAPS_PYTHON3} -c "import grpc, grpc_tools.protoc, google.protobuf"
    RESULT_VARIABLE probe OUTPUT_QUIET ERROR_QUIET)
  if(probe EQUAL 0)
    set(CMAPS_PYTHON_GRPC ON)
  endif()
endif()
set(CMAPS_PYTHON_GRPC ${CMAPS_PYTHON_GRPC} PARENT_SCOPE)
if(NOT CMAPS_PYTHON_GRPC)
  message(STATUS "cmaps: ${CMAPS_PYTHON3} lacks grpc / grpc_tools / protobuf: "
                 "no Python stubs (the Python client test will skip)")
  return()
endif()

# grpc.health.v1 too, from proto/grpc/health/v1/health.proto copied to
# grpc_health/v1/ (as grpcio-health-checking lays it out): a Python package named
# grpc/ would be hidden by grpcio's own. The wire names (package grpc.health.v1) stay.
set(health_dir ${CMAKE_CURRENT_BINARY_DIR}/proto)
configure_file(${PROJECT_SOURCE_DIR}/proto/grpc/health/v1/health.proto
               ${health_dir}/grpc_health/v1/health.proto COPYONLY)

set(outputs)
foreach(proto ${CMAPS_PROTO_FILES} ${health_dir}/grpc_health/v1/health.proto)
  get_filename_component(stem ${proto} NAME_WE)
  get_filename_component(folder ${proto} DIRECTORY)
  get_filename_component(version ${folder} NAME)
  get_filename_component(package ${folder} DIRECTORY)
  get_filename_component(package ${package} NAME)
  set(out ${CMAPS_PYTHON_OUT}/${package}/${version}/${stem})
  list(APPEND outputs ${out}_pb2.py ${out}_pb2.pyi ${out}_pb2_grpc.py)
endforeach()
add_custom_command(
  OUTPUT ${outputs}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAPS_PYTHON_OUT}
  COMMAND protobuf::protoc --proto_path=${PROJECT_SOURCE_DIR}/proto
    --python_out=${CMAPS_PYTHON_OUT} --pyi_out=${CMAPS_PYTHON_OUT} ${CMAPS_PROTO_FILES}
  COMMAND protobuf::protoc --proto_path=${health_dir}
    --python_out=${CMAPS_PYTHON_OUT} --pyi_out=${CMAPS_PYTHON_OUT}
    ${health_dir}/grpc_health/v1/health.proto
  COMMAND ${CMAPS_PYTHON3} -m grpc_tools.protoc --proto_path=${PROJECT_SOURCE_DIR}/proto
    --grpc_python_out=${CMAPS_PYTHON_OUT} ${CMAPS_PROTO_FILES}
  COMMAND ${CMAPS_PYTHON3} -m grpc_tools.protoc --proto_path=${health_dir}
    --grpc_python_out=${CMAPS_PYTHON_OUT} ${health_dir}/grpc_health/v1/health.proto
  DEPENDS ${CMAPS_PROTO_FILES} ${health_dir}/grpc_health/v1/health.proto
  COMMENT "Python stubs of cmaps.v1 and grpc.health.v1 into ${CMAPS_PYTHON_OUT}"
  VERBATIM)
add_custom_target(cmaps_python_stubs ALL DEPENDS ${outputs})
