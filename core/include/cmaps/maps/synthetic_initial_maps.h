// Initial maps for experiments, made from a benchmark folder's ground truth with
// controlled corruption (corruption.h) over a chosen set of pairs (pair_selection.h).
// The CLI-independent core of bench/make_initial_maps.cc (cmaps-make-initial-maps).
#ifndef CMAPS_MAPS_SYNTHETIC_INITIAL_MAPS_H_
#define CMAPS_MAPS_SYNTHETIC_INITIAL_MAPS_H_

#include <filesystem>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "cmaps/maps/corruption.h"
#include "cmaps/maps/pair_selection.h"
#include "cmaps/maps/vertex_map.h"

namespace cmaps {

enum class GroundTruthSource {
  kAuto,      // kTemplate when the folder has a corres/ subfolder, else kIdentity
  kTemplate,  // corres/<name>.vts (+ .sym.vts): faust5k, tosca5k, default collection
  kIdentity,  // identical connectivity, vertex k <-> vertex k (faust10); no mirror
};

struct SyntheticMapsOptions {
  // Shape names (file stems) in this order; empty: every mesh of the folder (.off,
  // .obj, .ply, .stl, any case), sorted by name.
  std::vector<std::string> shapes;
  GroundTruthSource ground_truth = GroundTruthSource::kAuto;
  PairSelectionOptions pairs;  // degree 0: all ordered pairs
  CorruptionOptions corruption;
  absl::Status Validate() const;
};

struct SyntheticMaps {
  std::vector<std::string> shape_names;  // shape index -> name, as written to CSV
  std::vector<VertexMap> maps;
  CorruptionSummary summary;
};

// Loads the meshes (LoadMesh) and their ground truth, selects the pairs and corrupts
// the maps. Fails on a missing folder or shape, a shape name given twice, two meshes
// with the same stem, fewer than 2 shapes, identity ground truth over meshes of
// different vertex counts, flips without mirrored ground truth, and on any load error.
absl::StatusOr<SyntheticMaps> MakeSyntheticInitialMaps(
    const std::filesystem::path& collection_dir, const SyntheticMapsOptions& options);

}  // namespace cmaps

#endif  // CMAPS_MAPS_SYNTHETIC_INITIAL_MAPS_H_
