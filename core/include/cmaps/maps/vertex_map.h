// Initial maps given on mesh vertices (what users and the CSV format hold), and their
// conversion to maps between samples (what the model graph M_init holds, Sec. 2.2).
//
// Snapping rule, shared by SnapToSamples and the CSV reader (initial_map_csv.h):
// a correspondence (source vertex v -> target vertex u) becomes a vote
// (vertex_to_sample[v] -> vertex_to_sample[u]). Each source sample takes the target
// sample voted by most of its correspondences. Ties go to the candidate whose closest
// voting source vertex is nearest (Euclidean, in the mesh's units) to the sample's own
// vertex, then to the candidate voted first. A correspondence on a vertex without a
// sample (vertex_to_sample < 0) is skipped and counted. Source samples without any
// vote stay kUnmapped: partial initial maps (landmarks, a subset of points) are
// legitimate input.
#ifndef CMAPS_MAPS_VERTEX_MAP_H_
#define CMAPS_MAPS_VERTEX_MAP_H_

#include <cstdint>
#include <vector>

#include "absl/status/statusor.h"
#include "cmaps/maps/model_graph.h"
#include "cmaps/shape/shape.h"

namespace cmaps {

// Correspondences source_vertices[r] -> target_vertices[r] between the input meshes
// of two shapes (0-based ids of the input files). Several rows may share a source
// vertex; the vote above decides.
struct VertexMap {
  int source = 0;                    // shape index
  int target = 0;                    // shape index
  double weight = 1.0;               // w_ij^init > 0
  std::vector<int> source_vertices;  // R ids into the source mesh
  std::vector<int> target_vertices;  // R ids into the target mesh
};

struct SnapSummary {
  int64_t rows = 0;            // correspondences read
  int64_t skipped_rows = 0;    // a vertex without a sample (vertex_to_sample < 0)
  int64_t outvoted_rows = 0;   // rows whose image lost the vote of their source sample
  int64_t mapped_samples = 0;  // source samples given an image
};

// Fails (InvalidArgument) on mismatched lengths, a vertex id out of range, a
// non-positive weight, or a source equal to the target. `source` and `target` are the
// shapes with indices map.source and map.target. Adds to `summary` when given.
absl::StatusOr<InitialMap> SnapToSamples(const VertexMap& map, const Shape& source,
                                         const Shape& target,
                                         SnapSummary* summary = nullptr);

}  // namespace cmaps

#endif  // CMAPS_MAPS_VERTEX_MAP_H_
