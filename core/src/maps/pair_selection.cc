// Seeded selection of the pairs of a synthetic model graph (see pair_selection.h).
#include "cmaps/maps/pair_selection.h"

#include <algorithm>
#include <numeric>
#include <random>

#include "absl/strings/str_cat.h"
#include "cmaps/base/status_macros.h"

namespace cmaps {

absl::Status PairSelectionOptions::Validate() const {
  if (degree < 0) {
    return absl::InvalidArgumentError(absl::StrCat("degree must be >= 0, got ", degree));
  }
  return absl::OkStatus();
}

absl::StatusOr<std::vector<std::pair<int, int>>> SelectPairs(
    int num_shapes, const PairSelectionOptions& options) {
  CMAPS_RETURN_IF_ERROR(options.Validate());
  if (num_shapes < 2 || num_shapes > kMaxPairSelectionShapes) {
    return absl::InvalidArgumentError(absl::StrCat(
        "need between 2 and ", kMaxPairSelectionShapes, " shapes, got ", num_shapes));
  }
  const int n = num_shapes;
  std::vector<std::pair<int, int>> pairs;
  if (options.degree == 0 || options.degree >= n - 1) {
    pairs.reserve(static_cast<size_t>(n) * (n - 1));
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) {
        if (i != j) pairs.emplace_back(i, j);
      }
    }
    return pairs;
  }

  std::mt19937_64 rng(options.seed);
  // adjacent[i * n + j]: an undirected edge {i, j}. n is a collection size (hundreds),
  // so the n x n flags are small.
  std::vector<char> adjacent(static_cast<size_t>(n) * n, 0);
  std::vector<int> degree(n, 0);
  auto add_edge = [&](int i, int j) {
    if (i == j || adjacent[static_cast<size_t>(i) * n + j]) return;
    adjacent[static_cast<size_t>(i) * n + j] = adjacent[static_cast<size_t>(j) * n + i] =
        1;
    ++degree[i];
    ++degree[j];
  };
  // A random Hamiltonian cycle (a single edge for n = 2) keeps the graph connected.
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::shuffle(order.begin(), order.end(), rng);
  for (int k = 0; k + 1 < n; ++k) add_edge(order[k], order[k + 1]);
  if (n > 2) add_edge(order[n - 1], order[0]);

  // Raise every degree to K: prefer partners that still need edges, so the graph stays
  // close to K-regular; fall back to any non-neighbour.
  std::vector<int> candidates;
  for (int k = 0; k < n; ++k) {
    const int i = order[k];
    while (degree[i] < options.degree) {
      candidates.clear();
      for (int j = 0; j < n; ++j) {
        if (j != i && !adjacent[static_cast<size_t>(i) * n + j] &&
            degree[j] < options.degree) {
          candidates.push_back(j);
        }
      }
      if (candidates.empty()) {
        for (int j = 0; j < n; ++j) {
          if (j != i && !adjacent[static_cast<size_t>(i) * n + j])
            candidates.push_back(j);
        }
      }
      if (candidates.empty()) break;  // i is adjacent to everyone
      std::uniform_int_distribution<size_t> pick(0, candidates.size() - 1);
      add_edge(i, candidates[pick(rng)]);
    }
  }
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      if (adjacent[static_cast<size_t>(i) * n + j]) pairs.emplace_back(i, j);
    }
  }
  return pairs;
}

}  // namespace cmaps
