// Consistent choice among candidate maps (see candidate_selection.h).
#include "cmaps/initial/candidate_selection.h"

#include <algorithm>
#include <cstdint>

#include "absl/container/flat_hash_map.h"

namespace cmaps {
namespace {

class Choices {
 public:
  Choices(int num_shapes, std::span<const std::pair<int, int>> pairs,
          std::span<const std::vector<PointMap>> candidates)
      : candidates_(candidates), chosen_(pairs.size(), 0), targets_(num_shapes) {
    for (size_t p = 0; p < pairs.size(); ++p) {
      index_[Key(pairs[p].first, pairs[p].second)] = static_cast<int>(p);
      targets_[pairs[p].first].push_back(pairs[p].second);
    }
  }

  // The current map i -> j, or null.
  const PointMap* Map(int i, int j) const {
    const auto it = index_.find(Key(i, j));
    return it == index_.end() ? nullptr : &candidates_[it->second][chosen_[it->second]];
  }
  // The shapes that i has a map to.
  const std::vector<int>& targets(int i) const { return targets_[i]; }
  int& chosen(int p) { return chosen_[p]; }
  std::vector<int> TakeChosen() { return std::move(chosen_); }

 private:
  static int64_t Key(int i, int j) { return (static_cast<int64_t>(i) << 32) | j; }

  std::span<const std::vector<PointMap>> candidates_;
  std::vector<int> chosen_;
  std::vector<std::vector<int>> targets_;
  absl::flat_hash_map<int64_t, int> index_;
};

int Image(const PointMap& map, int s) {
  return s >= 0 && s < static_cast<int>(map.size()) ? map[s] : kUnmapped;
}

// Mean over the samples of d_on(expected(s), actual(s)); false without any sample.
template <typename Expected, typename Actual>
bool MeanDistance(const Shape& on, int num_samples, Expected expected, Actual actual,
                  double* mean) {
  double total = 0.0;
  int count = 0;
  for (int s = 0; s < num_samples; ++s) {
    const int a = expected(s), b = actual(s);
    if (a < 0 || b < 0 || a >= on.distances.rows() || b >= on.distances.rows()) continue;
    total += on.distances(a, b);
    ++count;
  }
  if (count == 0) return false;
  *mean = total / count;
  return true;
}

// The cost of candidate `c` of the pair (i, j) under the other pairs' choices; false
// when no cycle closes through the pair.
bool CandidateCost(std::span<const Shape> shapes, const Choices& choices, int i, int j,
                   const PointMap& c, double* cost) {
  const int m = shapes[i].num_samples();
  double total = 0.0, term = 0.0;
  int terms = 0;
  if (const PointMap* back = choices.Map(j, i); back != nullptr) {
    if (MeanDistance(
            shapes[i], m, [](int s) { return s; },
            [&](int s) { return Image(*back, Image(c, s)); }, &term)) {
      total += term;
      ++terms;
    }
  }
  for (const int k : choices.targets(i)) {
    const PointMap* kj = k != j ? choices.Map(k, j) : nullptr;
    if (kj == nullptr) continue;
    const PointMap* ik = choices.Map(i, k);
    if (MeanDistance(
            shapes[j], m, [&](int s) { return Image(c, s); },
            [&](int s) { return Image(*kj, Image(*ik, s)); }, &term)) {
      total += term;
      ++terms;
    }
  }
  if (terms == 0) return false;
  *cost = total / terms;
  return true;
}

}  // namespace

double MapDistance(const Shape& target, const PointMap& a, const PointMap& b) {
  double mean = 0.0;
  MeanDistance(
      target, static_cast<int>(std::min(a.size(), b.size())), [&](int s) { return a[s]; },
      [&](int s) { return b[s]; }, &mean);
  return mean;
}

CandidateSelection SelectConsistentCandidates(
    std::span<const Shape> shapes, std::span<const std::pair<int, int>> pairs,
    std::span<const std::vector<PointMap>> candidates, int max_sweeps) {
  Choices choices(static_cast<int>(shapes.size()), pairs, candidates);
  CandidateSelection out;
  bool changed = true;
  while (changed && out.sweeps < max_sweeps) {
    changed = false;
    ++out.sweeps;
    for (size_t p = 0; p < pairs.size(); ++p) {
      if (candidates[p].size() < 2) continue;  // nothing to choose
      const auto [i, j] = pairs[p];
      const int current = choices.chosen(static_cast<int>(p));
      int best = current;
      double best_cost = 0.0;
      if (!CandidateCost(shapes, choices, i, j, candidates[p][current], &best_cost)) {
        continue;
      }
      for (int c = 0; c < static_cast<int>(candidates[p].size()); ++c) {
        double cost = 0.0;
        if (c != current &&
            CandidateCost(shapes, choices, i, j, candidates[p][c], &cost) &&
            cost < best_cost) {
          best = c;
          best_cost = cost;
        }
      }
      if (best != current) {
        choices.chosen(static_cast<int>(p)) = best;
        changed = true;
      }
    }
  }
  out.chosen = choices.TakeChosen();
  for (const int c : out.chosen) out.changed += c != 0;
  return out;
}

}  // namespace cmaps
