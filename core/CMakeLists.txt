# The cmaps core library: one static library per area, each with alias cmaps::<area>.
# No gRPC or protobuf here: core is shared by the CLI and the server.
add_subdirectory(src/base)
add_subdirectory(src/mesh)
add_subdirectory(src/shape)
add_subdirectory(src/collection)
add_subdirectory(src/eval)
add_subdirectory(src/store)
add_subdirectory(src/maps)
add_subdirectory(src/sync)
add_subdirectory(src/network)
add_subdirectory(src/initial)
add_subdirectory(src/pipeline)
add_subdirectory(src/transfer)
