// Reverse multi-source Dijkstra with decrease-only updates; see the header.
#include "network/internal/target_column.h"

#include <algorithm>
#include <functional>
#include <limits>

namespace cmaps::network_internal {
namespace {
constexpr float kInf = std::numeric_limits<float>::infinity();
// std::push_heap with std::greater gives a min-heap.
using Greater = std::greater<std::pair<float, int>>;
}  // namespace

TargetColumn::TargetColumn(const VertexLayout& layout, int target, bool track_next)
    : target_(target), track_next_(track_next) {
  const int nv = layout.num_vertices();
  distance_.assign(nv, kInf);
  image_.assign(nv, kUnmapped);
  if (track_next_) next_.assign(nv, -1);
  const int begin = layout.offset(target);
  for (int s = 0; s < layout.num_samples(target); ++s) {
    distance_[begin + s] = 0.0f;
    image_[begin + s] = s;
  }
  sources_begin_ = begin;
  sources_end_ = begin + layout.num_samples(target);
}

size_t TargetColumn::MemoryBytes() const {
  return distance_.capacity() * sizeof(float) + image_.capacity() * sizeof(int) +
         next_.capacity() * sizeof(int) + log_.capacity() * sizeof(Change) +
         heap_.capacity() * sizeof(std::pair<float, int>);
}

void TargetColumn::Set(int v, float d, int image, int next, bool log) {
  if (log) log_.push_back({v, distance_[v], image_[v]});
  distance_[v] = d;
  image_[v] = image;
  if (track_next_) next_[v] = next;
  heap_.emplace_back(d, v);
  std::push_heap(heap_.begin(), heap_.end(), Greater());
}

void TargetColumn::Solve(const ReverseGraph& graph) {
  heap_.clear();
  for (int v = sources_begin_; v < sources_end_; ++v) heap_.emplace_back(0.0f, v);
  std::make_heap(heap_.begin(), heap_.end(), Greater());
  Propagate(graph, /*log=*/false);
}

void TargetColumn::AddEdges(const ReverseGraph& graph, std::span<const GraphEdge> added,
                            bool log) {
  heap_.clear();
  for (const GraphEdge& e : added) {
    const float d = distance_[e.to] + e.weight;
    if (d < distance_[e.from]) Set(e.from, d, image_[e.to], e.to, log);
  }
  Propagate(graph, log);
}

void TargetColumn::Propagate(const ReverseGraph& graph, bool log) {
  while (!heap_.empty()) {
    std::pop_heap(heap_.begin(), heap_.end(), Greater());
    const auto [d, v] = heap_.back();
    heap_.pop_back();
    if (d > distance_[v]) continue;  // stale entry
    for (const InEdge& e : graph.in_edges(v)) {
      const float nd = d + e.weight;
      if (nd < distance_[e.from]) Set(e.from, nd, image_[v], v, log);
    }
  }
}

void TargetColumn::Undo() {
  // Reverse order restores the value each vertex had before the first change. `next` is
  // not restored: columns that track it are never updated with a log.
  for (auto it = log_.rbegin(); it != log_.rend(); ++it) {
    distance_[it->vertex] = it->distance;
    image_[it->vertex] = it->image;
  }
  log_.clear();
}

}  // namespace cmaps::network_internal
