// Incremental evaluation of candidate map pairs for M_seed; see seed_search.h.
#include "network/internal/seed_search.h"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <optional>

namespace cmaps::network_internal {

SeedSearch::SeedSearch(std::span<const Shape> shapes, const VertexLayout& layout,
                       double sigma, const NetworkOptions& options)
    : shapes_(shapes),
      layout_(layout),
      sigma_(sigma),
      options_(options),
      n_(layout.num_shapes()),
      knn_(layout.num_shapes()),
      graph_(layout),
      // Thread start-up and barriers cost more than small problems (a few ms per
      // region on a loaded machine).
      parallel_(static_cast<int64_t>(layout.num_vertices()) * layout.num_shapes() >=
                (int64_t{1} << 16)) {
  reverse_.resize(n_);
#pragma omp parallel for schedule(dynamic, 1) if (parallel_)
  for (int i = 0; i < n_; ++i) {
    knn_[i] = KnnGraph(shapes_[i].distances, options_.quality_neighbors);
    reverse_[i].resize(layout_.num_samples(i));
    for (int s = 0; s < layout_.num_samples(i); ++s) {
      for (int nb : knn_[i].neighbors(s)) reverse_[i][nb].push_back(s);
    }
  }
  targets_ = ChooseTargets(n_, options_.greedy_target_budget, options_.seed);
  target_slot_.assign(n_, -1);
  const int t = static_cast<int>(targets_.size());
  columns_.reserve(t);
  for (int k = 0; k < t; ++k) {
    target_slot_[targets_[k]] = k;
    columns_.emplace_back(layout_, targets_[k]);
  }
  // Cycles among T, drawn over T's indices (which keeps them sorted as shape ids).
  int64_t total_two = 0, total_three = 0;
  two_ = ChooseCycles(t, 2, options_.max_sampled_cycles, options_.seed, &total_two);
  three_ = ChooseCycles(t, 3, options_.max_sampled_cycles, options_.seed, &total_three);
  sampled_ = t < n_ || static_cast<int64_t>(two_.size()) < total_two ||
             static_cast<int64_t>(three_.size()) < total_three;
  for (std::vector<Cycle>* cycles : {&two_, &three_}) {
    for (Cycle& c : *cycles) {
      c.a = targets_[c.a];
      c.b = targets_[c.b];
      if (c.c >= 0) c.c = targets_[c.c];
    }
  }
  cycle_slot_.assign(static_cast<size_t>(n_) * t, -1);
  int slots = 0;
  auto use = [&](int i, int j) {
    int& slot = cycle_slot_[MapIndex(i, j)];
    if (slot < 0) slot = slots++;
  };
  for (const Cycle& c : two_) {
    use(c.a, c.b);
    use(c.b, c.a);
  }
  for (const Cycle& c : three_) {
    use(c.a, c.b);
    use(c.b, c.c);
    use(c.c, c.a);
  }
  cycle_maps_.resize(slots);
  cycle_undo_.resize(t);
}

size_t SeedSearch::MemoryBytes() const {
  size_t bytes = graph_.MemoryBytes();
  for (const BaseColumn& c : columns_) bytes += c.MemoryBytes();
  for (const auto& s : scratch_) bytes += s->MemoryBytes();
  bytes += cycle_slot_.capacity() * sizeof(int);
  for (const PointMap& m : cycle_maps_) bytes += m.capacity() * sizeof(int);
  for (const auto& u : cycle_undo_) bytes += u.capacity() * sizeof(CycleUndo);
  return bytes + map_sums_.capacity() * sizeof(TermSum);
}

void SeedSearch::EnsureScratch(int threads) {
  while (static_cast<int>(scratch_.size()) < threads) {
    scratch_.push_back(std::make_unique<ColumnScratch>(layout_));
  }
}

PointMap SeedSearch::Map(int i, int j) const {
  PointMap map(layout_.num_samples(i));
  columns_[target_slot_[j]].Map(graph_, i, map);
  return map;
}

TermSum SeedSearch::CycleSum(const Cycle& c) const {
  if (c.c < 0) {
    return CycleTerms(shapes_[c.a].distances, CycleMap(c.a, c.b), CycleMap(c.b, c.a), {},
                      sigma_);
  }
  return CycleTerms(shapes_[c.a].distances, CycleMap(c.a, c.b), CycleMap(c.b, c.c),
                    CycleMap(c.c, c.a), sigma_);
}

double SeedSearch::CyclesThrough(int i, const BaseColumn& into_i) const {
  const int t = static_cast<int>(targets_.size());
  // phi_it and phi_ti for every target t.
  std::vector<PointMap> from(t), to(t);
  for (int k = 0; k < t; ++k) {
    if (targets_[k] == i) continue;
    from[k] = Map(i, targets_[k]);
    to[k].resize(layout_.num_samples(targets_[k]));
    into_i.Map(graph_, targets_[k], to[k]);
  }
  const Eigen::MatrixXf& di = shapes_[i].distances;
  double worst = 0.0;
#pragma omp parallel for schedule(dynamic, 1) reduction(max : worst) if (parallel_)
  for (int k = 0; k < t; ++k) {
    if (targets_[k] == i) continue;
    worst = std::max(worst, CycleTerms(di, from[k], to[k], {}, sigma_).mean());
    PointMap between(layout_.num_samples(targets_[k]));  // phi_tt'
    for (int l = 0; l < t; ++l) {
      if (l == k || targets_[l] == i) continue;
      columns_[l].Map(graph_, targets_[k], between);
      worst = std::max(worst, CycleTerms(di, from[k], between, to[l], sigma_).mean());
    }
  }
  return worst;
}

SeedCriteria SeedSearch::Criteria(const std::vector<TermSum>& maps,
                                  const std::vector<TermSum>& two,
                                  const std::vector<TermSum>& three) const {
  SeedCriteria c;
  for (const TermSum& t : two) c.cycle = std::max(c.cycle, t.mean());
  for (const TermSum& t : three) c.cycle = std::max(c.cycle, t.mean());
  double sum = 0.0;
  int count = 0;
  for (int i = 0; i < n_; ++i) {
    for (int j : targets_) {
      if (i == j) continue;
      const double m = maps[MapIndex(i, j)].mean();
      if (options_.compare_max_neighbor_quality) {
        c.neighbor = std::max(c.neighbor, m);
      } else {
        sum += m;
        ++count;
      }
    }
  }
  if (!options_.compare_max_neighbor_quality && count > 0) c.neighbor = sum / count;
  return c;
}

void SeedSearch::NeighborDelta(int i, int j, std::span<const std::pair<int, int>> changed,
                               TermSum* sum, PointMap* cycle_map) const {
  const int offset = layout_.offset(i);
  const BaseColumn& column = columns_[target_slot_[j]];
  // Current images, each derived once (a non-base sample's costs its out-edges).
  constexpr int kUnknown = -3;
  std::vector<int> current(layout_.num_samples(i), kUnknown);
  auto phi = [&](int s) {
    int& t = current[s];
    if (t == kUnknown) t = column.Image(graph_, offset + s);
    return t;
  };
  // old[s]: image before the update for changed samples, kNotChanged otherwise.
  constexpr int kNotChanged = -2;
  std::vector<int> old(layout_.num_samples(i), kNotChanged);
  for (const auto& [vertex, image] : changed) old[vertex - offset] = image;
  const Eigen::MatrixXf& di = shapes_[i].distances;
  const Eigen::MatrixXf& dj = shapes_[j].distances;
  const double inv = 1.0 / sigma_;
  auto term = [&](int s, int nb, int ts, int tn) {
    if (ts < 0 || tn < 0) {
      sum->unmapped += 1;
      return;
    }
    sum->sum += std::abs(static_cast<double>(di(s, nb)) - dj(ts, tn)) * inv;
    sum->count += 1;
  };
  auto untermed = [&](int s, int nb, int ts, int tn) {
    if (ts < 0 || tn < 0) {
      sum->unmapped -= 1;
      return;
    }
    sum->sum -= std::abs(static_cast<double>(di(s, nb)) - dj(ts, tn)) * inv;
    sum->count -= 1;
  };
  for (const auto& entry : changed) {
    const int s = entry.first - offset;
    const int now = phi(s);
    if (cycle_map != nullptr) (*cycle_map)[s] = now;
    // Edges (s, nb): every one touches a changed sample.
    for (int nb : knn_[i].neighbors(s)) {
      const int nb_now = phi(nb);
      untermed(s, nb, old[s], old[nb] != kNotChanged ? old[nb] : nb_now);
      term(s, nb, now, nb_now);
    }
    // Edges (r, s) from unchanged r (changed r were counted by their own out-edges).
    for (int r : reverse_[i][s]) {
      if (old[r] != kNotChanged) continue;
      const int r_now = phi(r);
      untermed(r, s, r_now, old[s]);
      term(r, s, r_now, now);
    }
  }
}

void SeedSearch::Start(std::span<const GraphEdge> tree_edges) {
  for (const GraphEdge& e : tree_edges) graph_.Add(e);
#pragma omp parallel if (parallel_)
  {
#pragma omp single
    EnsureScratch(omp_get_num_threads());
    ColumnScratch& scratch = *scratch_[omp_get_thread_num()];
#pragma omp for schedule(dynamic, 1)
    for (BaseColumn& column : columns_) column.Solve(graph_, scratch);
  }
  const int t = static_cast<int>(targets_.size());
#pragma omp parallel for schedule(dynamic, 16) if (parallel_)
  for (int ik = 0; ik < n_ * t; ++ik) {
    if (const int slot = cycle_slot_[ik]; slot >= 0)
      cycle_maps_[slot] = Map(ik / t, targets_[ik % t]);
  }
  map_sums_.assign(static_cast<size_t>(n_) * t, TermSum());
#pragma omp parallel for schedule(dynamic, 1) if (parallel_)
  for (int ik = 0; ik < n_ * t; ++ik) {
    const int i = ik / t, j = targets_[ik % t];
    if (i == j) continue;
    map_sums_[ik] = NeighborTerms(shapes_[i].distances, knn_[i], shapes_[j].distances,
                                  Map(i, j), sigma_);
  }
  two_sums_.resize(two_.size());
  three_sums_.resize(three_.size());
#pragma omp parallel for schedule(dynamic, 16) if (parallel_)
  for (size_t k = 0; k < two_.size(); ++k) two_sums_[k] = CycleSum(two_[k]);
#pragma omp parallel for schedule(dynamic, 16) if (parallel_)
  for (size_t k = 0; k < three_.size(); ++k) three_sums_[k] = CycleSum(three_[k]);
  criteria_ = Criteria(map_sums_, two_sums_, three_sums_);
}

void SeedSearch::UpdateColumn(int k, std::span<const GraphEdge> edges,
                              ColumnScratch& scratch,
                              std::vector<std::pair<int, int>>& changed,
                              std::vector<TermSum>& maps, std::vector<char>& affected) {
  const int j = targets_[k];
  columns_[k].AddEdges(graph_, edges, scratch, &changed);
  cycle_undo_[k].clear();
  // Column k only writes the entries (i, j): no race between columns.
  for (size_t begin = 0; begin < changed.size();) {
    const int i = layout_.shape_of(changed[begin].first);
    size_t end = begin;
    while (end < changed.size() && layout_.shape_of(changed[end].first) == i) ++end;
    const size_t ij = MapIndex(i, j);
    affected[ij] = 1;
    const int slot = cycle_slot_[ij];
    NeighborDelta(i, j, std::span(changed).subspan(begin, end - begin), &maps[ij],
                  slot >= 0 ? &cycle_maps_[slot] : nullptr);
    if (slot >= 0) {
      for (size_t c = begin; c < end; ++c) {
        cycle_undo_[k].push_back(
            {slot, changed[c].first - layout_.offset(i), changed[c].second});
      }
    }
    begin = end;
  }
}

SeedSearch::Outcome SeedSearch::Try(std::span<const GraphEdge> edges, int shape) {
  // With a sampled T, the cycles through `shape` are measured on a column of target
  // `shape`: T's own when shape is in T, else a probe solved for this candidate (before
  // the edges only when the relaxed bound needs the value before).
  const bool through = targets_.size() < static_cast<size_t>(n_);
  const bool own = target_slot_[shape] >= 0;
  std::optional<BaseColumn> probe;
  double through_before = 0.0;
  if (through && !own) probe.emplace(layout_, shape);
  if (through && options_.relax_cycle_bound) {
    EnsureScratch(1);
    if (probe) probe->Solve(graph_, *scratch_[0]);
    through_before = CyclesThrough(shape, own ? columns_[target_slot_[shape]] : *probe);
  }
  for (const GraphEdge& e : edges) graph_.Add(e);
  std::vector<char> affected(map_sums_.size(), 0);
  std::vector<TermSum> maps = map_sums_;
#pragma omp parallel if (parallel_)
  {
#pragma omp single
    EnsureScratch(omp_get_num_threads());
    ColumnScratch& scratch = *scratch_[omp_get_thread_num()];
    // Samples whose image in S_j changed, with the image they had before, sorted by
    // vertex (so grouped by shape); one buffer per thread.
    std::vector<std::pair<int, int>> changed;
    const int t = static_cast<int>(targets_.size());
#pragma omp for schedule(dynamic, 1)
    for (int k = 0; k < t + (probe ? 1 : 0); ++k) {
      if (k == t) {  // the probe
        if (options_.relax_cycle_bound) {
          probe->AddEdges(graph_, edges, scratch, &changed);
        } else {
          probe->Solve(graph_, scratch);
        }
        continue;
      }
      UpdateColumn(k, edges, scratch, changed, maps, affected);
    }
  }
  bool any_change = false;
  for (char a : affected) any_change |= a != 0;
  auto hit = [&](int a, int b) { return affected[MapIndex(a, b)] != 0; };
  std::vector<TermSum> two = two_sums_, three = three_sums_;
  if (any_change) {
#pragma omp parallel for schedule(dynamic, 16) if (parallel_)
    for (size_t k = 0; k < two_.size(); ++k) {
      const Cycle& c = two_[k];
      if (hit(c.a, c.b) || hit(c.b, c.a)) two[k] = CycleSum(c);
    }
#pragma omp parallel for schedule(dynamic, 16) if (parallel_)
    for (size_t k = 0; k < three_.size(); ++k) {
      const Cycle& c = three_[k];
      if (hit(c.a, c.b) || hit(c.b, c.c) || hit(c.c, c.a)) {
        three[k] = CycleSum(c);
      }
    }
  }
  const SeedCriteria next = Criteria(maps, two, three);
  const double through_after =
      through ? CyclesThrough(shape, own ? columns_[target_slot_[shape]] : *probe) : 0.0;
  Outcome outcome = Outcome::kAccepted;
  const double bound =
      options_.relax_cycle_bound
          ? std::max({options_.max_cycle_quality, criteria_.cycle, through_before})
          : options_.max_cycle_quality;
  if (!(std::max(next.cycle, through_after) <= bound)) {
    outcome = Outcome::kRefusedCycle;
  } else if (!(next.neighbor < criteria_.neighbor)) {
    outcome = Outcome::kRefusedNeighbor;
  }
  if (outcome == Outcome::kAccepted) {
    for (BaseColumn& c : columns_) c.ClearLog();
    map_sums_ = std::move(maps);
    two_sums_ = std::move(two);
    three_sums_ = std::move(three);
    criteria_ = next;
    return outcome;
  }
#pragma omp parallel for schedule(dynamic, 1) if (parallel_)
  for (size_t k = 0; k < columns_.size(); ++k) {
    columns_[k].Undo();
    for (const CycleUndo& u : cycle_undo_[k]) cycle_maps_[u.slot][u.sample] = u.before;
  }
  for (auto it = edges.rbegin(); it != edges.rend(); ++it) graph_.RemoveLast(*it);
  return outcome;
}

}  // namespace cmaps::network_internal
