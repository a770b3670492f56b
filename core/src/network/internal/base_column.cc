// Reverse multi-source Dijkstra stored at base points; see the header.
#include "network/internal/base_column.h"

#include <algorithm>
#include <functional>
#include <limits>

namespace cmaps::network_internal {
namespace {
constexpr float kInf = std::numeric_limits<float>::infinity();
// std::push_heap with std::greater gives a min-heap (as in TargetColumn).
using Greater = std::greater<std::pair<float, int>>;
}  // namespace

ColumnScratch::ColumnScratch(const VertexLayout& layout)
    : vertex(layout.num_vertices()), base(layout.num_base_points()) {}

void ColumnScratch::NextEpoch() {
  if (++epoch != 0) return;
  std::fill(vertex.begin(), vertex.end(), Vertex());
  std::fill(base.begin(), base.end(), Base());
  epoch = 1;
}

size_t ColumnScratch::MemoryBytes() const {
  return vertex.capacity() * sizeof(Vertex) + base.capacity() * sizeof(Base) +
         read.capacity() * sizeof(int) + heap.capacity() * sizeof(std::pair<float, int>);
}

BaseColumn::BaseColumn(const VertexLayout& layout, int target)
    : layout_(layout), target_(target) {
  value_.assign(layout.num_base_points(), {kInf, kUnmapped});
}

size_t BaseColumn::MemoryBytes() const {
  return value_.capacity() * sizeof(ColumnValue) + log_.capacity() * sizeof(Change);
}

template <class BaseValue>
ColumnValue BaseColumn::Derive(const GreedyGraph& graph, int v, int skip,
                               BaseValue base) const {
  ColumnValue best{kInf, kUnmapped};
  float best_base = kInf;
  int best_vertex = 0;
  const std::span<const BaseOutEdge> out = graph.out_edges(v);
  for (const BaseOutEdge& e : out.first(out.size() - skip)) {
    const ColumnValue u = base(e.base_point);
    const float d = u.distance + e.weight;
    if (d < best.distance) {
      best = {d, u.image};
      best_base = u.distance;
      best_vertex = layout_.base_point_vertex(e.base_point);
    } else if (d == best.distance && d < kInf) {
      const int vertex = layout_.base_point_vertex(e.base_point);
      if (u.distance < best_base || (u.distance == best_base && vertex < best_vertex)) {
        best = {d, u.image};
        best_base = u.distance;
        best_vertex = vertex;
      }
    }
  }
  return best;
}

ColumnValue BaseColumn::Value(const GreedyGraph& graph, int v) const {
  const int bp = layout_.base_point(v);
  if (bp >= 0) return value_[bp];
  if (layout_.shape_of(v) == target_) return {0.0f, v - layout_.offset(target_)};
  return Derive(graph, v, 0, [this](int u) { return value_[u]; });
}

void BaseColumn::Map(const GreedyGraph& graph, int i, std::span<int> out) const {
  const int m = layout_.num_samples(i);
  if (const int rank = layout_.base_rank(i); rank >= 0) {
    const int begin = layout_.base_point_of(rank, 0);
    for (int s = 0; s < m; ++s) out[s] = value_[begin + s].image;
    return;
  }
  if (i == target_) {
    for (int s = 0; s < m; ++s) out[s] = s;
    return;
  }
  const auto current = [this](int u) { return value_[u]; };
  const int offset = layout_.offset(i);
  for (int s = 0; s < m; ++s) out[s] = Derive(graph, offset + s, 0, current).image;
}

ColumnValue BaseColumn::Get(const GreedyGraph& graph, ColumnScratch& s, int v,
                            bool fresh) {
  const int bp = layout_.base_point(v);
  if (bp >= 0) return value_[bp];
  ColumnScratch::Vertex& x = s.vertex[v];
  if (x.during_at == s.epoch) return x.during;
  if (layout_.shape_of(v) == target_) return {0.0f, v - layout_.offset(target_)};
  if (fresh) return {kInf, kUnmapped};
  if (x.before_at != s.epoch) {
    const int skip = x.pending_at == s.epoch ? x.pending : 0;
    x.before = Derive(graph, v, skip, [&](int u) {
      const ColumnScratch::Base& b = s.base[u];
      return b.at == s.epoch ? b.before : value_[u];
    });
    x.before_at = s.epoch;
    s.read.push_back(v);
  }
  return x.before;
}

void BaseColumn::Set(ColumnScratch& s, int v, float d, int image, bool log) {
  if (const int bp = layout_.base_point(v); bp >= 0) {
    if (ColumnScratch::Base& b = s.base[bp]; log && b.at != s.epoch) {
      b.at = s.epoch;
      b.before = value_[bp];
      log_.push_back({bp, b.before});
    }
    value_[bp] = {d, image};
  } else {
    s.vertex[v].during = {d, image};
    s.vertex[v].during_at = s.epoch;
  }
  s.heap.emplace_back(d, v);
  std::push_heap(s.heap.begin(), s.heap.end(), Greater());
}

void BaseColumn::Solve(const GreedyGraph& graph, ColumnScratch& s) {
  s.NextEpoch();
  std::fill(value_.begin(), value_.end(), ColumnValue{kInf, kUnmapped});
  log_.clear();
  s.heap.clear();
  const int begin = layout_.offset(target_), m = layout_.num_samples(target_);
  if (const int rank = layout_.base_rank(target_); rank >= 0) {
    for (int t = 0; t < m; ++t) value_[layout_.base_point_of(rank, t)] = {0.0f, t};
  }
  for (int v = begin; v < begin + m; ++v) s.heap.emplace_back(0.0f, v);
  std::make_heap(s.heap.begin(), s.heap.end(), Greater());
  Propagate(graph, s, /*fresh=*/true);
}

void BaseColumn::Propagate(const GreedyGraph& graph, ColumnScratch& s, bool fresh) {
  while (!s.heap.empty()) {
    std::pop_heap(s.heap.begin(), s.heap.end(), Greater());
    const auto [d, v] = s.heap.back();
    s.heap.pop_back();
    const ColumnValue at = Get(graph, s, v, fresh);
    if (d > at.distance) continue;  // stale entry
    for (const InEdge& e : graph.in_edges(v)) {
      const float nd = d + e.weight;
      const float old = Get(graph, s, e.from, fresh).distance;
      if (nd < old) {
        Set(s, e.from, nd, at.image, /*log=*/!fresh);
      } else if (!fresh && nd == old) {
        s.vertex[e.from].tie_at = s.epoch;  // read only for non-base vertices
      }
    }
  }
}

void BaseColumn::AddEdges(const GreedyGraph& graph, std::span<const GraphEdge> added,
                          ColumnScratch& s, std::vector<std::pair<int, int>>* changed) {
  s.NextEpoch();
  s.heap.clear();
  s.read.clear();
  const size_t logged = log_.size();
  for (const GraphEdge& e : added) {
    if (layout_.base_point(e.from) >= 0) continue;
    ColumnScratch::Vertex& x = s.vertex[e.from];
    if (x.pending_at != s.epoch) {
      x.pending_at = s.epoch;
      x.pending = 0;
    }
    ++x.pending;
  }
  for (const GraphEdge& e : added) {
    const ColumnValue to = Get(graph, s, e.to, false);
    const float from = Get(graph, s, e.from, false).distance;
    const float d = to.distance + e.weight;
    if (d < from) {
      Set(s, e.from, d, to.image, /*log=*/true);
    } else if (d == from) {
      s.vertex[e.from].tie_at = s.epoch;
    }
  }
  Propagate(graph, s, /*fresh=*/false);

  changed->clear();
  for (size_t k = logged; k < log_.size(); ++k) {
    const Change& c = log_[k];
    if (value_[c.base_point].image != c.before.image) {
      changed->push_back({layout_.base_point_vertex(c.base_point), c.before.image});
    }
  }
  // A non-base vertex whose distance did not decrease keeps its image unless a changed
  // base point now ties with it (flagged by the relaxation).
  for (int v : s.read) {
    const ColumnScratch::Vertex& x = s.vertex[v];
    if (x.during_at != s.epoch && x.tie_at != s.epoch) continue;
    const int before = x.before.image;
    if (Value(graph, v).image != before) changed->push_back({v, before});
  }
  std::sort(changed->begin(), changed->end());
}

void BaseColumn::Undo() {
  for (auto it = log_.rbegin(); it != log_.rend(); ++it) {
    value_[it->base_point] = it->before;
  }
  log_.clear();
}

}  // namespace cmaps::network_internal
