// Incremental evaluation of candidate map pairs for M_seed; see seed_search.h.
#include "network/internal/seed_search.h"

#include <algorithm>

namespace cmaps::network_internal {

SeedSearch::SeedSearch(std::span<const Shape> shapes, const VertexLayout& layout,
                       double sigma, const NetworkOptions& options)
    : shapes_(shapes),
      layout_(layout),
      sigma_(sigma),
      options_(options),
      n_(layout.num_shapes()),
      knn_(layout.num_shapes()),
      graph_(layout.num_vertices()),
      // Thread start-up and barriers cost more than small problems (a few ms per
      // region on a loaded machine).
      parallel_(static_cast<int64_t>(layout.num_vertices()) * layout.num_shapes() >=
                (int64_t{1} << 16)) {
#pragma omp parallel for schedule(dynamic, 1) if (parallel_)
  for (int i = 0; i < n_; ++i) {
    knn_[i] = KnnGraph(shapes_[i].distances, options_.quality_neighbors);
  }
  columns_.reserve(n_);
  for (int j = 0; j < n_; ++j) columns_.emplace_back(layout_, j, /*track_next=*/false);
  int64_t total_two = 0, total_three = 0;
  two_ = ChooseCycles(n_, 2, options_.max_sampled_cycles, options_.seed, &total_two);
  three_ = ChooseCycles(n_, 3, options_.max_sampled_cycles, options_.seed, &total_three);
  sampled_ = static_cast<int64_t>(two_.size()) < total_two ||
             static_cast<int64_t>(three_.size()) < total_three;
}

size_t SeedSearch::MemoryBytes() const {
  size_t bytes = 0;
  for (const TargetColumn& c : columns_) bytes += c.MemoryBytes();
  return bytes + map_sums_.capacity() * sizeof(TermSum);
}

std::span<const int> SeedSearch::Phi(int i, int j) const {
  return columns_[j].image().subspan(layout_.offset(i), layout_.num_samples(i));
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
    for (int j = 0; j < n_; ++j) {
      if (i == j) continue;
      const double m = maps[static_cast<size_t>(i) * n_ + j].mean();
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

void SeedSearch::Start(std::span<const GraphEdge> tree_edges) {
  for (const GraphEdge& e : tree_edges) graph_.Add(e);
#pragma omp parallel for schedule(dynamic, 1) if (parallel_)
  for (int j = 0; j < n_; ++j) columns_[j].Solve(graph_);
  map_sums_.assign(static_cast<size_t>(n_) * n_, TermSum());
#pragma omp parallel for schedule(dynamic, 1) if (parallel_)
  for (int ij = 0; ij < n_ * n_; ++ij) {
    const int i = ij / n_, j = ij % n_;
    if (i == j) continue;
    map_sums_[ij] =
        NeighborTerms(shapes_[i].distances, knn_[i], shapes_[j].distances, Phi(i, j), sigma_);
  }
  const PhiView phi = [this](int i, int j) { return Phi(i, j); };
  two_sums_.resize(two_.size());
  three_sums_.resize(three_.size());
#pragma omp parallel for schedule(dynamic, 16) if (parallel_)
  for (size_t k = 0; k < two_.size(); ++k) {
    two_sums_[k] = EvaluateCycle(shapes_, phi, two_[k], sigma_);
  }
#pragma omp parallel for schedule(dynamic, 16) if (parallel_)
  for (size_t k = 0; k < three_.size(); ++k) {
    three_sums_[k] = EvaluateCycle(shapes_, phi, three_[k], sigma_);
  }
  criteria_ = Criteria(map_sums_, two_sums_, three_sums_);
}

SeedSearch::Outcome SeedSearch::Try(std::span<const GraphEdge> edges) {
  for (const GraphEdge& e : edges) graph_.Add(e);
  std::vector<char> affected(static_cast<size_t>(n_) * n_, 0);
#pragma omp parallel for schedule(dynamic, 1) if (parallel_)
  for (int j = 0; j < n_; ++j) {
    TargetColumn& column = columns_[j];
    column.AddEdges(graph_, edges, /*log=*/true);
    // Column j only writes the entries (i, j): no race.
    for (const TargetColumn::Change& c : column.log()) {
      if (column.image()[c.vertex] != c.image) {
        affected[static_cast<size_t>(layout_.shape_of(c.vertex)) * n_ + j] = 1;
      }
    }
  }
  std::vector<int> changed_maps;
  for (int ij = 0; ij < n_ * n_; ++ij) {
    if (affected[ij]) changed_maps.push_back(ij);
  }
  std::vector<TermSum> maps = map_sums_;
#pragma omp parallel for schedule(dynamic, 4) if (parallel_)
  for (size_t k = 0; k < changed_maps.size(); ++k) {
    const int i = changed_maps[k] / n_, j = changed_maps[k] % n_;
    maps[changed_maps[k]] =
        NeighborTerms(shapes_[i].distances, knn_[i], shapes_[j].distances, Phi(i, j), sigma_);
  }
  auto hit = [&](int a, int b) { return affected[static_cast<size_t>(a) * n_ + b] != 0; };
  const PhiView phi = [this](int i, int j) { return Phi(i, j); };
  std::vector<TermSum> two = two_sums_, three = three_sums_;
  if (!changed_maps.empty()) {
#pragma omp parallel for schedule(dynamic, 16) if (parallel_)
    for (size_t k = 0; k < two_.size(); ++k) {
      const Cycle& c = two_[k];
      if (hit(c.a, c.b) || hit(c.b, c.a)) two[k] = EvaluateCycle(shapes_, phi, c, sigma_);
    }
#pragma omp parallel for schedule(dynamic, 16) if (parallel_)
    for (size_t k = 0; k < three_.size(); ++k) {
      const Cycle& c = three_[k];
      if (hit(c.a, c.b) || hit(c.b, c.c) || hit(c.c, c.a)) {
        three[k] = EvaluateCycle(shapes_, phi, c, sigma_);
      }
    }
  }
  const SeedCriteria next = Criteria(maps, two, three);
  Outcome outcome = Outcome::kAccepted;
  if (!(next.cycle <= options_.max_cycle_quality)) {
    outcome = Outcome::kRefusedCycle;
  } else if (!(next.neighbor < criteria_.neighbor)) {
    outcome = Outcome::kRefusedNeighbor;
  }
  if (outcome == Outcome::kAccepted) {
    for (TargetColumn& c : columns_) c.ClearLog();
    map_sums_ = std::move(maps);
    two_sums_ = std::move(two);
    three_sums_ = std::move(three);
    criteria_ = next;
    return outcome;
  }
#pragma omp parallel for schedule(dynamic, 1) if (parallel_)
  for (int j = 0; j < n_; ++j) columns_[j].Undo();
  for (auto it = edges.rbegin(); it != edges.rend(); ++it) graph_.RemoveLast(it->to);
  return outcome;
}

}  // namespace cmaps::network_internal
