// A tiny generated collection for the CLI tests: 6 figures of 400-600 vertices as OFF
// files, and initial maps from their ground truth as a CSV, so that a build skips the
// slow built-in matcher and takes about a second.
#ifndef CMAPS_TESTS_CLIENT_TINY_COLLECTION_H_
#define CMAPS_TESTS_CLIENT_TINY_COLLECTION_H_

#include <filesystem>
#include <string>
#include <vector>

#include "cmaps/mesh/triangle_mesh.h"

namespace cmaps::testing_client {

struct TinyCollection {
  std::vector<TriangleMesh> meshes;  // figure_00 .. figure_05, as written
};

// Writes <shapes_dir>/figure_0k.off (and its corres/) and the initial-maps CSV.
TinyCollection MakeTinyCollection(const std::filesystem::path& shapes_dir,
                                  const std::filesystem::path& initial_maps_csv);

// An ascii PLY of `mesh` with vertex colours that vary smoothly over the surface.
void WriteColoredPly(const TriangleMesh& mesh, const std::filesystem::path& path);

}  // namespace cmaps::testing_client

#endif  // CMAPS_TESTS_CLIENT_TINY_COLLECTION_H_
