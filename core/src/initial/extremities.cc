// Extremities and their matching (see extremities.h).
#include "cmaps/initial/extremities.h"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <utility>
#include <vector>

namespace cmaps {
namespace {

int UsableSamples(const Shape& shape) {
  return std::min<int>(shape.num_samples(), static_cast<int>(shape.distances.rows()));
}

// AGD(s) = mean_t d(s, t) over the samples.
Eigen::VectorXd AverageGeodesicDistances(const Shape& shape) {
  const int m = UsableSamples(shape);
  Eigen::VectorXd agd(m);
  for (int i = 0; i < m; ++i) {
    agd[i] = shape.distances.row(i).head(m).cast<double>().sum() / std::max(1, m - 1);
  }
  return agd;
}

bool IsLocalMaximum(const Shape& shape, const Eigen::VectorXd& agd, int i,
                    double radius) {
  for (int j = 0; j < agd.size(); ++j) {
    if (j == i || shape.distances(i, j) >= radius) continue;
    // Ties go to the lower index, so a flat top gives one extremity.
    if (agd[j] > agd[i] || (agd[j] == agd[i] && j < i)) return false;
  }
  return true;
}

// Distances among a shape's extremities in units of its mean AGD.
Eigen::MatrixXd ExtremityDistances(const Shape& shape, const std::vector<int>& points) {
  const double unit = std::max(AverageGeodesicDistances(shape).mean(), 1e-12);
  const int k = static_cast<int>(points.size());
  Eigen::MatrixXd d(k, k);
  for (int a = 0; a < k; ++a) {
    for (int b = 0; b < k; ++b) d(a, b) = shape.distances(points[a], points[b]) / unit;
  }
  return d;
}

struct Pair {
  int a = 0, b = 0;  // indices into the source / target extremities
};

// W of extremities.h between all candidates; zero between candidates that share an
// extremity (a map is one-to-one).
Eigen::MatrixXd Agreements(const std::vector<Pair>& candidates, const Eigen::MatrixXd& ds,
                           const Eigen::MatrixXd& dt, double tolerance) {
  const int c = static_cast<int>(candidates.size());
  Eigen::MatrixXd w = Eigen::MatrixXd::Zero(c, c);
  for (int x = 0; x < c; ++x) {
    for (int y = 0; y < c; ++y) {
      const Pair& p = candidates[x];
      const Pair& q = candidates[y];
      if (p.a == q.a || p.b == q.b) continue;
      const double s = ds(p.a, q.a), t = dt(p.b, q.b);
      const double scale = tolerance * 0.5 * (s + t) + 1e-12;
      w(x, y) = std::exp(-((s - t) * (s - t)) / (scale * scale));
    }
  }
  return w;
}

struct ChosenSet {
  std::vector<int> candidates;  // sorted
  double agreement = 0.0;
};

// Greedy growth from `seed` (see extremities.h).
ChosenSet Grow(int seed, const std::vector<Pair>& candidates, const Eigen::MatrixXd& w,
               int num_source, int num_target, double min_agreement) {
  ChosenSet out;
  out.candidates.push_back(seed);
  std::vector<bool> used_a(num_source, false), used_b(num_target, false);
  used_a[candidates[seed].a] = used_b[candidates[seed].b] = true;
  Eigen::VectorXd support = w.col(seed);
  while (true) {
    int best = -1;
    for (int c = 0; c < static_cast<int>(candidates.size()); ++c) {
      if (used_a[candidates[c].a] || used_b[candidates[c].b]) continue;
      if (best < 0 || support[c] > support[best]) best = c;
    }
    if (best < 0 ||
        support[best] < min_agreement * static_cast<double>(out.candidates.size())) {
      break;
    }
    out.agreement += support[best];
    out.candidates.push_back(best);
    used_a[candidates[best].a] = used_b[candidates[best].b] = true;
    support += w.col(best);
  }
  std::sort(out.candidates.begin(), out.candidates.end());
  return out;
}

int Shared(const std::vector<int>& x, const std::vector<int>& y) {
  std::vector<int> both;
  std::set_intersection(x.begin(), x.end(), y.begin(), y.end(), std::back_inserter(both));
  return static_cast<int>(both.size());
}

// The best sets, each sharing fewer than half of its pairs with every better one.
std::vector<ChosenSet> DistinctBest(std::vector<ChosenSet> sets, int count) {
  std::stable_sort(sets.begin(), sets.end(), [](const ChosenSet& x, const ChosenSet& y) {
    return x.agreement > y.agreement;
  });
  std::vector<ChosenSet> out;
  for (ChosenSet& set : sets) {
    if (static_cast<int>(out.size()) >= count) break;
    const bool distinct = std::all_of(out.begin(), out.end(), [&](const ChosenSet& kept) {
      return 2 * Shared(set.candidates, kept.candidates) <
             static_cast<int>(set.candidates.size());
    });
    if (distinct) out.push_back(std::move(set));
  }
  return out;
}

}  // namespace

absl::Status ExtremityOptions::Validate() const {
  if (!(radius > 0.0 && std::isfinite(radius))) {
    return absl::InvalidArgumentError("extremity radius must be finite and > 0");
  }
  if (max_extremities < 2 || max_extremities > 64) {
    return absl::InvalidArgumentError("max_extremities must be in [2, 64]");
  }
  if (!(tolerance > 0.0 && std::isfinite(tolerance))) {
    return absl::InvalidArgumentError("extremity tolerance must be finite and > 0");
  }
  if (!(min_agreement > 0.0 && min_agreement <= 1.0)) {
    return absl::InvalidArgumentError("min_agreement must be in (0, 1]");
  }
  if (min_landmarks < 2) return absl::InvalidArgumentError("min_landmarks must be >= 2");
  return absl::OkStatus();
}

std::vector<int> FindExtremities(const Shape& shape, const ExtremityOptions& options) {
  if (UsableSamples(shape) < 2) return {};
  const Eigen::VectorXd agd = AverageGeodesicDistances(shape);
  std::vector<double> sorted(agd.data(), agd.data() + agd.size());
  std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
  const double median = sorted[sorted.size() / 2];
  std::vector<int> out;
  for (int i = 0; i < agd.size(); ++i) {
    if (agd[i] > median && IsLocalMaximum(shape, agd, i, options.radius))
      out.push_back(i);
  }
  std::stable_sort(out.begin(), out.end(), [&](int x, int y) { return agd[x] > agd[y]; });
  if (static_cast<int>(out.size()) > options.max_extremities) {
    out.resize(options.max_extremities);
  }
  return out;
}

std::vector<ExtremityMatch> MatchExtremities(const Shape& source,
                                             const std::vector<int>& source_extremities,
                                             const Shape& target,
                                             const std::vector<int>& target_extremities,
                                             const ExtremityOptions& options,
                                             int alternatives) {
  const int ns = static_cast<int>(source_extremities.size());
  const int nt = static_cast<int>(target_extremities.size());
  if (ns < options.min_landmarks || nt < options.min_landmarks) return {};
  std::vector<Pair> candidates;
  for (int a = 0; a < ns; ++a) {
    for (int b = 0; b < nt; ++b) candidates.push_back({a, b});
  }
  const Eigen::MatrixXd w =
      Agreements(candidates, ExtremityDistances(source, source_extremities),
                 ExtremityDistances(target, target_extremities), options.tolerance);
  std::vector<ChosenSet> sets;
  for (int seed = 0; seed < static_cast<int>(candidates.size()); ++seed) {
    ChosenSet set = Grow(seed, candidates, w, ns, nt, options.min_agreement);
    if (static_cast<int>(set.candidates.size()) >= options.min_landmarks) {
      sets.push_back(std::move(set));
    }
  }
  std::vector<ExtremityMatch> out;
  for (const ChosenSet& set : DistinctBest(std::move(sets), std::max(1, alternatives))) {
    ExtremityMatch match;
    match.map.assign(source.num_samples(), kUnmapped);
    for (const int c : set.candidates) {
      match.map[source_extremities[candidates[c].a]] =
          target_extremities[candidates[c].b];
    }
    match.num_matches = static_cast<int>(set.candidates.size());
    match.agreement = set.agreement;
    out.push_back(std::move(match));
  }
  return out;
}

}  // namespace cmaps
