// The graph G as the greedy augmentation of M_seed (Sec. 5.3) grows it: the in-edges of
// every vertex (for reverse Dijkstra) and the out-edges of every non-base vertex, whose
// heads are base points (what lets the greedy keep its distances at base points only,
// see base_column.h). Edges are appended per candidate and removed last-first when the
// candidate is refused.
#ifndef CMAPS_NETWORK_INTERNAL_GREEDY_GRAPH_H_
#define CMAPS_NETWORK_INTERNAL_GREEDY_GRAPH_H_

#include <cstddef>
#include <span>
#include <vector>

#include "cmaps/network/query_index.h"
#include "network/internal/target_column.h"

namespace cmaps::network_internal {

// An out-edge of a non-base vertex: its weight and its head as a base point.
struct BaseOutEdge {
  float weight;
  int base_point;
};

class GreedyGraph {
 public:
  // `layout` must outlive the graph.
  explicit GreedyGraph(const VertexLayout& layout)
      : layout_(layout), in_(layout.num_vertices()), out_(layout.num_vertices()) {}

  // Precondition (G's structure, Sec. 5): an edge out of a non-base vertex ends at a
  // base point.
  void Add(const GraphEdge& e) {
    in_[e.to].push_back({e.from, e.weight});
    if (layout_.base_point(e.from) < 0) {
      out_[e.from].push_back({e.weight, layout_.base_point(e.to)});
    }
  }
  // Undoes the most recent Add of `e`.
  void RemoveLast(const GraphEdge& e) {
    in_[e.to].pop_back();
    if (layout_.base_point(e.from) < 0) out_[e.from].pop_back();
  }
  std::span<const InEdge> in_edges(int v) const { return in_[v]; }
  // Empty for base vertices.
  std::span<const BaseOutEdge> out_edges(int v) const { return out_[v]; }
  const VertexLayout& layout() const { return layout_; }

  size_t MemoryBytes() const {
    size_t bytes = (in_.capacity() + out_.capacity()) * sizeof(std::vector<InEdge>);
    for (const auto& e : in_) bytes += e.capacity() * sizeof(InEdge);
    for (const auto& e : out_) bytes += e.capacity() * sizeof(BaseOutEdge);
    return bytes;
  }

 private:
  const VertexLayout& layout_;
  std::vector<std::vector<InEdge>> in_;
  std::vector<std::vector<BaseOutEdge>> out_;
};

}  // namespace cmaps::network_internal

#endif  // CMAPS_NETWORK_INTERNAL_GREEDY_GRAPH_H_
