# Unit tests mirror core/ paths: tests/<area>/<file>_test.cc.
add_subdirectory(mesh)
add_subdirectory(shape)
add_subdirectory(collection)
add_subdirectory(eval)
add_subdirectory(store)
add_subdirectory(maps)
add_subdirectory(sync)
add_subdirectory(client)
