// Query index of G: construction by reverse Dijkstra per target shape, and lookups.
#include "cmaps/network/query_index.h"

#include <algorithm>
#include <cmath>

#include "absl/strings/str_cat.h"
#include "cmaps/base/status_macros.h"
#include "network/internal/target_column.h"

namespace cmaps {

using network_internal::ReverseGraph;
using network_internal::TargetColumn;

absl::StatusOr<VertexLayout> VertexLayout::Create(std::vector<int> sample_counts,
                                                  std::vector<int> base_shapes) {
  const int n = static_cast<int>(sample_counts.size());
  if (n == 0) return absl::InvalidArgumentError("a network needs at least one shape");
  if (base_shapes.empty()) return absl::InvalidArgumentError("no base shape");
  VertexLayout layout;
  layout.offsets_.assign(n + 1, 0);
  int64_t total = 0;
  for (int i = 0; i < n; ++i) {
    if (sample_counts[i] < 1) {
      return absl::InvalidArgumentError(absl::StrCat("shape ", i, " has no sample"));
    }
    total += sample_counts[i];
    if (total > (int64_t{1} << 30)) {
      return absl::InvalidArgumentError("too many samples in the collection");
    }
    layout.offsets_[i + 1] = static_cast<int>(total);
  }
  layout.vertex_shape_.resize(total);
  for (int i = 0; i < n; ++i) {
    std::fill(layout.vertex_shape_.begin() + layout.offsets_[i],
              layout.vertex_shape_.begin() + layout.offsets_[i + 1], i);
  }
  layout.base_rank_.assign(n, -1);
  for (size_t r = 0; r < base_shapes.size(); ++r) {
    const int b = base_shapes[r];
    if (b < 0 || b >= n) {
      return absl::InvalidArgumentError(absl::StrCat("base shape ", b, " out of range"));
    }
    if (layout.base_rank_[b] >= 0) {
      return absl::InvalidArgumentError(absl::StrCat("base shape ", b, " listed twice"));
    }
    layout.base_rank_[b] = static_cast<int>(r);
    layout.base_offsets_.push_back(layout.num_base_points_);
    layout.num_base_points_ += sample_counts[b];
    for (int s = 0; s < sample_counts[b]; ++s) {
      layout.base_point_vertex_.push_back(layout.offsets_[b] + s);
    }
  }
  layout.counts_ = std::move(sample_counts);
  layout.bases_ = std::move(base_shapes);
  return layout;
}

absl::StatusOr<QueryIndex> QueryIndex::Build(VertexLayout layout,
                                             std::span<const GraphEdge> edges) {
  const int nv = layout.num_vertices();
  const int n = layout.num_shapes();
  if (nv == 0) return absl::InvalidArgumentError("empty layout");
  QueryIndex index;
  ReverseGraph graph(nv);
  std::vector<int> out_count(nv + 1, 0);
  for (const GraphEdge& e : edges) {
    if (e.from < 0 || e.from >= nv || e.to < 0 || e.to >= nv) {
      return absl::InvalidArgumentError(
          absl::StrCat("edge ", e.from, " -> ", e.to, " outside the ", nv, " vertices"));
    }
    if (!(e.weight > 0.0f) || !std::isfinite(e.weight)) {
      return absl::InvalidArgumentError("edge weights must be finite and > 0");
    }
    if (layout.shape_of(e.from) == layout.shape_of(e.to)) {
      return absl::InvalidArgumentError("an edge of G must join two different shapes");
    }
    if (layout.base_point(e.from) < 0) {
      if (layout.base_point(e.to) < 0) {
        return absl::InvalidArgumentError(
            absl::StrCat("edge ", e.from, " -> ", e.to, " joins two non-base points"));
      }
      ++out_count[e.from + 1];
    }
    graph.Add(e);
  }
  // Out-edges of non-base vertices, CSR.
  for (int v = 0; v < nv; ++v) out_count[v + 1] += out_count[v];
  index.out_begin_ = out_count;
  index.out_edges_.resize(out_count[nv]);
  {
    std::vector<int> fill(out_count.begin(), out_count.end() - 1);
    for (const GraphEdge& e : edges) {
      if (layout.base_point(e.from) >= 0) continue;
      const int at = fill[e.from]++;
      index.out_edges_[at] = {e.weight, layout.base_point(e.to)};
    }
  }
  const int nb = layout.num_base_points();
  index.table_.resize(static_cast<size_t>(n) * nb);
  // One reverse Dijkstra per target shape; columns are independent.
  const bool parallel = static_cast<int64_t>(nv) * n >= (int64_t{1} << 16);
#pragma omp parallel for schedule(dynamic, 1) if (parallel)
  for (int j = 0; j < n; ++j) {
    TargetColumn column(layout, j, /*track_next=*/true);
    column.Solve(graph);
    Entry* row = index.table_.data() + static_cast<size_t>(j) * nb;
    for (int u = 0; u < nb; ++u) {
      const int v = layout.base_point_vertex(u);
      row[u] = {column.distance()[v], column.image()[v], column.next()[v]};
    }
  }
  index.layout_ = std::move(layout);
  return index;
}

size_t QueryIndex::MemoryBytes() const {
  return table_.capacity() * sizeof(Entry) + out_begin_.capacity() * sizeof(int) +
         out_edges_.capacity() * sizeof(OutEdge);
}

absl::Status QueryIndex::CheckIds(int i, int s, int j) const {
  const int n = layout_.num_shapes();
  if (i < 0 || i >= n || j < 0 || j >= n) {
    return absl::InvalidArgumentError(
        absl::StrCat("shape ids ", i, ", ", j, " must be in [0, ", n, ")"));
  }
  if (s < 0 || s >= layout_.num_samples(i)) {
    return absl::InvalidArgumentError(absl::StrCat(
        "sample ", s, " of shape ", i, " must be in [0, ", layout_.num_samples(i), ")"));
  }
  return absl::OkStatus();
}

int QueryIndex::BestOutEdge(int v, int j, float* distance) const {
  float best = std::numeric_limits<float>::infinity();
  int best_u = -1;
  const size_t nb = layout_.num_base_points();
  const Entry* row = table_.data() + static_cast<size_t>(j) * nb;
  for (int e = out_begin_[v]; e < out_begin_[v + 1]; ++e) {
    const OutEdge& edge = out_edges_[e];
    const float d = edge.weight + row[edge.base_point].distance;
    if (d < best) {
      best = d;
      best_u = edge.base_point;
    }
  }
  *distance = best;
  return best_u;
}

absl::StatusOr<std::vector<int>> QueryIndex::Path(int i, int s, int j) const {
  CMAPS_RETURN_IF_ERROR(CheckIds(i, s, j));
  std::vector<int> path = {layout_.vertex(i, s)};
  // A shortest path visits a base point at most once, and alternates at worst between
  // base and non-base points; the bound only guards against a corrupt table.
  const int max_steps = 2 * layout_.num_base_points() + 2;
  int cur = path.back();
  for (int step = 0; layout_.shape_of(cur) != j; ++step) {
    if (step > max_steps) return absl::InternalError("route does not reach its target");
    const int u = layout_.base_point(cur);
    int next;
    if (u >= 0) {
      const Entry& e = At(j, u);
      if (e.image == kUnmapped) return std::vector<int>{};
      next = e.next;
    } else {
      float d;
      const int best = BestOutEdge(cur, j, &d);
      if (best < 0 || !std::isfinite(d)) return std::vector<int>{};
      next = layout_.base_point_vertex(best);
    }
    if (next < 0 || next >= layout_.num_vertices()) {
      return absl::InternalError("route leaves the network");
    }
    path.push_back(next);
    cur = next;
  }
  return path;
}

absl::StatusOr<PointLookup> QueryIndex::Lookup(int i, int s, int j,
                                               bool with_route) const {
  CMAPS_RETURN_IF_ERROR(CheckIds(i, s, j));
  PointLookup result;
  if (i == j) {
    result.image = s;
    result.distance = 0.0;
    if (with_route) result.route = {i};
    return result;
  }
  float distance;
  result.image = Resolve(i, s, j, &distance);
  result.distance = distance;
  if (result.image == kUnmapped) {
    result.distance = std::numeric_limits<double>::infinity();
    return result;
  }
  if (with_route) {
    absl::StatusOr<std::vector<int>> path = Path(i, s, j);
    if (!path.ok()) return path.status();
    result.route.reserve(path->size());
    for (int w : *path) result.route.push_back(layout_.shape_of(w));
  }
  return result;
}

int QueryIndex::Resolve(int i, int s, int j, float* distance) const {
  if (const int rank = layout_.base_rank(i); rank >= 0) {
    const Entry& e = At(j, layout_.base_point_of(rank, s));
    *distance = e.distance;
    return e.image;
  }
  const int best = BestOutEdge(layout_.vertex(i, s), j, distance);
  return best >= 0 && std::isfinite(*distance) ? At(j, best).image : kUnmapped;
}

int QueryIndex::Image(int i, int s, int j, float* distance) const {
  if (i != j) return Resolve(i, s, j, distance);
  *distance = 0.0f;
  return s;
}

absl::StatusOr<PointMap> QueryIndex::MapSamples(int i, int j) const {
  CMAPS_RETURN_IF_ERROR(CheckIds(i, 0, j));
  const int m = layout_.num_samples(i);
  PointMap map(m, kUnmapped);
  if (i == j) {
    for (int s = 0; s < m; ++s) map[s] = s;
    return map;
  }
  const size_t nb = layout_.num_base_points();
  const Entry* row = table_.data() + static_cast<size_t>(j) * nb;
  const int begin = layout_.offset(i);
  if (layout_.is_base(i)) {
    const int u0 = layout_.base_point(begin);
    for (int s = 0; s < m; ++s) map[s] = row[u0 + s].image;
    return map;
  }
  for (int s = 0; s < m; ++s) {
    float d;
    const int best = BestOutEdge(begin + s, j, &d);
    if (best >= 0 && std::isfinite(d)) map[s] = row[best].image;
  }
  return map;
}

}  // namespace cmaps
