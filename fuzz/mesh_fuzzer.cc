// Fuzz target of the mesh readers (mesh/mesh_io.h, ParseMesh): the bytes are read as a
// file of the format CMAPS_FUZZ_MESH_FILE names (one target per format; PLY and STL
// cover their ascii and binary forms, chosen by the bytes). Limits as small as a
// fuzzer's inputs, so that an allocation the file's size does not justify shows.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "cmaps/mesh/mesh_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  cmaps::MeshLoadOptions options;
  options.max_file_bytes = 1 << 20;
  options.max_vertices = 1 << 16;
  options.max_faces = 1 << 17;
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  (void)cmaps::ParseMesh(bytes, CMAPS_FUZZ_MESH_FILE, options);
  return 0;
}
