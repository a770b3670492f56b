// Synthetic initial maps for experiments: ground-truth correspondences (through a
// template, eval/ground_truth.h) with seeded, controlled corruption of three kinds the
// field meets in real initial maps: wrong correspondences (outliers), local jitter
// (slightly misplaced correspondences) and whole maps flipped left-right (intrinsic
// descriptors cannot tell a body from its mirror image: Ren et al. 2018,
// docs/REFERENCES.md).
//
// For a pair (S, T) with templates gt_S, gt_T there is one row per template point k:
// source vertex gt_S[k] -> target vertex gt_T[k], or gt_T_mirrored[k] for a flipped
// map. Then, per map and in this order:
//   - wrong: exactly round(wrong_fraction * K) rows get a wrong target. With
//     wrong_patch_rings = 0 the rows are chosen at random, each independently, and get
//     a target vertex drawn uniformly among all target vertices except the correct
//     one. With wrong_patch_rings = R > 0 they come in patches, the way a matcher's
//     mistakes look (a region mapped onto another region): a random seed row's source
//     vertex, with all rows whose source vertex is within R edge steps of it, is sent
//     onto random vertices within R steps of one uniformly drawn target vertex; seeds
//     are drawn until the count is reached (the last patch is cut to it). Independent
//     wrong rows are mostly outvoted when the rows are snapped to samples (vertex_map.h:
//     ~10 template points per sample for FAUST at M = 512): measured on 10 faust5k
//     shapes at M = 256, wrong_fraction 0.3 left a mean sample-level error of 0.029
//     (units of sqrt(area)); patches survive the vote;
//   - jitter: exactly round(jitter_fraction * K) of the other rows get a target vertex
//     drawn uniformly among the vertices within jitter_rings edge steps (k-ring on the
//     mesh's vertex adjacency, so it is intrinsic) of the correct one, itself excluded;
//     a vertex without neighbours keeps its target.
// Exactly round(flip_fraction * #pairs) maps, chosen at random, are flipped.
// Deterministic given the seed (std::mt19937_64): every map has its own generator,
// seeded from (seed, source, target), so a map does not change when other pairs are
// added or removed.
#ifndef CMAPS_MAPS_CORRUPTION_H_
#define CMAPS_MAPS_CORRUPTION_H_

#include <cstdint>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "cmaps/eval/ground_truth.h"
#include "cmaps/maps/vertex_map.h"
#include "cmaps/mesh/triangle_mesh.h"

namespace cmaps {

struct CorruptionOptions {
  double wrong_fraction = 0.0;   // in [0, 1]: rows per map with a random wrong target
  double jitter_fraction = 0.0;  // in [0, 1 - wrong_fraction]: rows moved locally
  int wrong_patch_rings = 0;     // in [0, 64]: 0 independent wrong rows, R patches
  int jitter_rings = 2;          // >= 1: radius of the jitter in edge steps
  double flip_fraction = 0.0;    // in [0, 1]: maps using the mirrored ground truth
  double weight = 1.0;           // w_ij^init written for every map, > 0
  uint64_t seed = 1;
  absl::Status Validate() const;
};

struct CorruptionSummary {
  int maps = 0;
  int flipped_maps = 0;
  int64_t rows = 0;
  int64_t wrong_rows = 0;
  int64_t wrong_patches = 0;  // with wrong_patch_rings > 0
  int64_t jittered_rows = 0;  // rows whose target actually moved
  std::string BriefReport() const;
};

// meshes[i] and truth[i] describe shape i; pairs are (source, target) shape indices.
// Fails (InvalidArgument) on bad options, mismatched sizes, out-of-range or equal
// pair indices, templates of different lengths, a template vertex outside its mesh,
// or flip_fraction > 0 while a flipped map's target has no mirrored ground truth.
absl::StatusOr<std::vector<VertexMap>> MakeCorruptedMaps(
    std::span<const TriangleMesh> meshes, std::span<const ShapeGroundTruth> truth,
    std::span<const std::pair<int, int>> pairs, const CorruptionOptions& options,
    CorruptionSummary* summary = nullptr);

}  // namespace cmaps

#endif  // CMAPS_MAPS_CORRUPTION_H_
