// The query index of the correspondence network G (Huang et al. 2012, eq 15).
//
// Edges of G leave a non-base point only towards base points (its Y maps), so for a
// non-base s in S_i,
//   dist_G(s, S_j) = min over out-edges (s -> u) of w(s, u) + D(u, S_j),
// where D(u, S_j) is the distance from base point u to the nearest point of S_j. The
// index stores, for every base point u (all samples of all base shapes) and every shape
// j: D(u, S_j), the sample of S_j that attains it (phi_bj(u) of eq 15) and the next
// vertex of a shortest path (to rebuild the route). That is |B| M n entries of 12 bytes,
// never O(n^2 M). Column j is filled by one reverse multi-source Dijkstra from all points
// of S_j (OpenMP across columns). A lookup reads |B| entries for a non-base point, one
// for a base point.
//
// Unreachable targets (possible only when some maps have kUnmapped entries; with a
// spanning M_seed of total maps every shape is reachable): image kUnmapped, distance
// +inf, empty route. phi_ii is the identity (distance 0, route {i}).
#ifndef CMAPS_NETWORK_QUERY_INDEX_H_
#define CMAPS_NETWORK_QUERY_INDEX_H_

#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "cmaps/maps/point_map.h"

namespace cmaps {

// Vertex numbering of G: sample s of shape i is the global vertex offset(i) + s. Base
// points (all samples of the base shapes) get their own dense numbering.
class VertexLayout {
 public:
  VertexLayout() = default;
  // sample_counts[i] = M_i >= 1; base_shapes: distinct ids in [0, n), at least one.
  static absl::StatusOr<VertexLayout> Create(std::vector<int> sample_counts,
                                             std::vector<int> base_shapes);

  int num_shapes() const { return static_cast<int>(counts_.size()); }
  int num_vertices() const { return offsets_.empty() ? 0 : offsets_.back(); }
  int num_base_points() const { return num_base_points_; }
  int num_samples(int shape) const { return counts_[shape]; }
  int offset(int shape) const { return offsets_[shape]; }
  int vertex(int shape, int sample) const { return offsets_[shape] + sample; }
  int shape_of(int vertex) const { return vertex_shape_[vertex]; }
  // Rank of `shape` among the base shapes, or -1.
  int base_rank(int shape) const { return base_rank_[shape]; }
  bool is_base(int shape) const { return base_rank_[shape] >= 0; }
  // Base-point number of a global vertex, or -1 for a non-base vertex.
  int base_point(int vertex) const {
    const int r = base_rank_[vertex_shape_[vertex]];
    return r < 0 ? -1 : base_point_of(r, vertex - offsets_[vertex_shape_[vertex]]);
  }
  int base_point_vertex(int base_point) const { return base_point_vertex_[base_point]; }
  // Base-point number of sample s of the base shape of rank `rank`.
  int base_point_of(int rank, int sample) const { return base_offsets_[rank] + sample; }
  const std::vector<int>& sample_counts() const { return counts_; }
  const std::vector<int>& base_shapes() const { return bases_; }

 private:
  std::vector<int> counts_, offsets_, vertex_shape_;
  std::vector<int> bases_, base_rank_, base_offsets_, base_point_vertex_;
  int num_base_points_ = 0;
};

// A directed edge of G between global vertices, with its eq 14 weight (> 0, finite).
struct GraphEdge {
  int from = 0;
  int to = 0;
  float weight = 0.0f;
};

// Answer of one point query (eq 15).
struct PointLookup {
  int image = kUnmapped;  // phi_ij(s), a sample of S_j
  double distance = std::numeric_limits<double>::infinity();  // dist_G(s, phi_ij(s))
  std::vector<int> route;  // shapes visited by a shortest path, S_i first and S_j last
                           // (empty when unmapped or when the route was not asked for)
};

class QueryIndex {
 public:
  QueryIndex() = default;

  // Fills the table from the edges of G (each vertex id valid, weight > 0 and finite;
  // parallel edges allowed, the lightest counts). Every head of an out-edge of a
  // non-base vertex must be a base point (InvalidArgument otherwise): that is what makes
  // lookups O(|B|).
  static absl::StatusOr<QueryIndex> Build(VertexLayout layout,
                                          std::span<const GraphEdge> edges);

  const VertexLayout& layout() const { return layout_; }

  // phi_ij(s) (eq 15) with its distance, and the route through G when with_route
  // (off by default: the route costs O(|B|^2) reads, the image O(|B|)).
  // InvalidArgument for ids out of range.
  absl::StatusOr<PointLookup> Lookup(int i, int s, int j, bool with_route = false) const;
  // phi_ij(s) (kUnmapped when unreachable) and its distance, for callers that checked
  // the ids once for many points (the server, per request): no status, no route.
  int Image(int i, int s, int j, float* distance) const;
  // phi_ij on every sample of S_i (M_i entries, kUnmapped where unreachable).
  absl::StatusOr<PointMap> MapSamples(int i, int j) const;
  // Global vertex ids of a shortest path from (i, s) to phi_ij(s), both ends included
  // ({vertex(i, s)} when i == j; empty when unreachable).
  absl::StatusOr<std::vector<int>> Path(int i, int s, int j) const;

  // Bytes held by the table and the out-edge lists.
  size_t MemoryBytes() const;

 private:
  struct Entry {
    float distance;  // D(u, S_j)
    int32_t image;   // argmin sample of S_j, or kUnmapped
    int32_t next;    // next global vertex of a shortest path, -1 at S_j or unreachable
  };
  const Entry& At(int target, int base_point) const {
    return table_[static_cast<size_t>(target) * layout_.num_base_points() + base_point];
  }
  absl::Status CheckIds(int i, int s, int j) const;
  // phi_ij(s) for S_i != S_j (eq 15) and its distance.
  int Resolve(int i, int s, int j, float* distance) const;
  // Lightest out-edge of non-base vertex v towards S_j: its base point, or -1.
  int BestOutEdge(int v, int j, float* distance) const;

  VertexLayout layout_;
  std::vector<Entry> table_;  // num_shapes rows (targets) x num_base_points
  // An out-edge of a non-base vertex: weight and head side by side, so that a lookup
  // reads one cache line per vertex, not one per array.
  struct OutEdge {
    float weight;
    int32_t base_point;  // the head, as a base point
  };
  std::vector<int> out_begin_;  // num_vertices + 1 (CSR over non-base vertices)
  std::vector<OutEdge> out_edges_;
};

}  // namespace cmaps

#endif  // CMAPS_NETWORK_QUERY_INDEX_H_
