// Shortest distances of every vertex of G to one target shape S_j, by a reverse
// multi-source Dijkstra (all samples of S_j at distance 0, edges followed backwards, each
// vertex remembering which sample of S_j reached it). Supports decrease-only updates when
// edges are added (the greedy augmentation of M_seed, Sec. 5.3) with an undo log, so a
// rejected candidate costs only the vertices it touched.
#ifndef CMAPS_NETWORK_INTERNAL_TARGET_COLUMN_H_
#define CMAPS_NETWORK_INTERNAL_TARGET_COLUMN_H_

#include <span>
#include <vector>

#include "cmaps/network/query_index.h"

namespace cmaps::network_internal {

struct InEdge {
  int from;
  float weight;
};

// In-edges of G grouped by head vertex; edges can be appended and removed last-first.
class ReverseGraph {
 public:
  explicit ReverseGraph(int num_vertices) : in_(num_vertices) {}
  void Add(const GraphEdge& e) { in_[e.to].push_back({e.from, e.weight}); }
  // Undoes the most recent Add of an edge into `to`.
  void RemoveLast(int to) { in_[to].pop_back(); }
  std::span<const InEdge> in_edges(int v) const { return in_[v]; }
  int num_vertices() const { return static_cast<int>(in_.size()); }

 private:
  std::vector<std::vector<InEdge>> in_;
};

class TargetColumn {
 public:
  // track_next: also keep the next vertex of a shortest path (for the query index).
  TargetColumn(const VertexLayout& layout, int target, bool track_next);

  // Full solve from the sources over `graph`.
  void Solve(const ReverseGraph& graph);
  // `added` were just appended to `graph`: relaxes them and propagates the decreases.
  // With log = true every changed vertex is recorded so that Undo() can restore it.
  void AddEdges(const ReverseGraph& graph, std::span<const GraphEdge> added, bool log);
  void Undo();
  void ClearLog() { log_.clear(); }

  struct Change {
    int vertex;
    float distance;  // value before the change
    int image;
  };
  const std::vector<Change>& log() const { return log_; }

  int target() const { return target_; }
  std::span<const float> distance() const { return distance_; }
  std::span<const int> image() const { return image_; }  // sample of S_j or kUnmapped
  std::span<const int> next() const { return next_; }    // empty unless track_next
  size_t MemoryBytes() const;

 private:
  void Propagate(const ReverseGraph& graph, bool log);
  void Set(int v, float d, int image, int next, bool log);

  int target_;
  bool track_next_;
  int sources_begin_ = 0;  // global vertices of S_j: [sources_begin_, sources_end_)
  int sources_end_ = 0;
  std::vector<float> distance_;
  std::vector<int> image_;
  std::vector<int> next_;
  std::vector<Change> log_;
  std::vector<std::pair<float, int>> heap_;  // min-heap on distance
};

}  // namespace cmaps::network_internal

#endif  // CMAPS_NETWORK_INTERNAL_TARGET_COLUMN_H_
