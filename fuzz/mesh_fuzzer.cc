// Fuzz target of the mesh readers (mesh/mesh_io.h, ParseMesh): the bytes are read as a
// file of the format CMAPS_FUZZ_MESH_FILE names (one target per format; PLY and STL
// cover their ascii and binary forms, chosen by the bytes). Limits as small as a
// fuzzer's inputs, so that an allocation the file's size does not justify shows. The
// PLY target also drives the vertex property reader (mesh/ply_properties.h), which
// shares the PLY parser but reads other properties, and point clouds.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "cmaps/mesh/mesh_io.h"
#include "cmaps/mesh/ply_properties.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  cmaps::MeshLoadOptions options;
  options.max_file_bytes = 1 << 20;
  options.max_vertices = 1 << 16;
  options.max_faces = 1 << 17;
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  (void)cmaps::ParseMesh(bytes, CMAPS_FUZZ_MESH_FILE, options);
  if (std::string_view(CMAPS_FUZZ_MESH_FILE).ends_with(".ply")) {
    const auto listed = cmaps::ListPlyVertexProperties(bytes, CMAPS_FUZZ_MESH_FILE);
    std::vector<std::string> names;  // every scalar the vertices declare
    for (const cmaps::PlyProperty& p :
         listed.value_or(std::vector<cmaps::PlyProperty>())) {
      if (!p.is_list) names.push_back(p.name);
    }
    (void)cmaps::ReadPlyVertexProperties(bytes, CMAPS_FUZZ_MESH_FILE, names, options);
  }
  return 0;
}
