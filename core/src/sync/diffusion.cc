// Diffusion-and-sharpening from one base shape (Sec. 3.1, eqs 1-2); the conventions,
// the weights and the k_max rule are documented in cmaps/sync/diffusion.h.
#include "cmaps/sync/diffusion.h"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "cmaps/base/status_macros.h"

namespace cmaps {
namespace {

using Clock = std::chrono::steady_clock;

// Below this many entries to touch, a step runs on one thread.
constexpr int64_t kSerialWork = 1 << 16;

// Row-major sparse rows being assembled, then handed to Eigen in one copy.
struct RowBuilder {
  std::vector<int> outer = {0};
  std::vector<int> inner;
  std::vector<double> values;

  SoftMap Finish(int rows, int cols) const {
    Eigen::Map<const SoftMap> view(rows, cols, static_cast<Eigen::Index>(values.size()),
                                   outer.data(), inner.data(), values.data());
    return SoftMap(view);
  }
};

// A dense accumulator of one output row, with the list of the columns it touched so
// that clearing it costs the row's size, not M.
class RowAccumulator {
 public:
  explicit RowAccumulator(int cols) : value_(cols, 0.0), used_(cols, 0) {}

  void Add(int col, double v) {
    if (!used_[col]) {
      used_[col] = 1;
      touched_.push_back(col);
    }
    value_[col] += v;
  }

  // Appends the row to `out` after pruning: entries below prune_threshold x mass go
  // (but a row with mass always keeps its largest entry, the lowest column on a tie),
  // then only the `cap` largest stay (cap 0: all); the kept entries are rescaled to the
  // row's mass. Clears the accumulator.
  void Emit(double prune_threshold, int cap, RowBuilder& out) {
    double mass = 0.0;
    for (const int c : touched_) mass += value_[c];
    kept_.clear();
    if (mass > 0.0) {
      const double floor = prune_threshold * mass;
      int largest = -1;
      for (const int c : touched_) {
        if (value_[c] > 0.0 && value_[c] >= floor) kept_.push_back(c);
        if (value_[c] > 0.0 && (largest < 0 || value_[c] > value_[largest] ||
                                (value_[c] == value_[largest] && c < largest))) {
          largest = c;
        }
      }
      // Every entry below the floor (more than 1 / prune_threshold of them): the row
      // keeps its largest entry, as the sharpening's pruning does, rather than vanish.
      if (kept_.empty() && largest >= 0) kept_.push_back(largest);
      if (cap > 0 && static_cast<int>(kept_.size()) > cap) {
        std::nth_element(
            kept_.begin(), kept_.begin() + cap, kept_.end(), [&](int a, int b) {
              return value_[a] > value_[b] || (value_[a] == value_[b] && a < b);
            });
        kept_.resize(cap);
      }
      double kept_mass = 0.0;
      for (const int c : kept_) kept_mass += value_[c];
      const double scale = kept_mass > 0.0 ? mass / kept_mass : 0.0;
      std::sort(kept_.begin(), kept_.end());
      for (const int c : kept_) {
        out.inner.push_back(c);
        out.values.push_back(value_[c] * scale);
      }
    }
    out.outer.push_back(static_cast<int>(out.inner.size()));
    for (const int c : touched_) {
      value_[c] = 0.0;
      used_[c] = 0;
    }
    touched_.clear();
  }

 private:
  std::vector<double> value_;
  std::vector<char> used_;
  std::vector<int> touched_;
  std::vector<int> kept_;
};

// Eq 1 for one target shape i: sum over maps (j -> i) of P_j * (w_ji X_ji). X_ji is a
// point map, so the product moves entry (s, u) of P_j to column X_ji(u).
SoftMap WalkStep(const std::vector<SoftMap>& previous, const ModelGraph& graph, int i,
                 int base_samples, int target_samples, const DiffusionOptions& options) {
  RowAccumulator row(target_samples);
  RowBuilder out;
  for (int s = 0; s < base_samples; ++s) {
    for (const int index : graph.in_maps(i)) {
      const InitialMap& map = graph.maps()[index];
      const SoftMap& p = previous[map.source];
      if (p.nonZeros() == 0) continue;
      for (SoftMap::InnerIterator it(p, s); it; ++it) {
        const int t = map.map[it.col()];
        if (t != kUnmapped) row.Add(t, map.weight * it.value());
      }
    }
    row.Emit(options.prune_threshold, options.max_row_nonzeros, out);
  }
  return out.Finish(base_samples, target_samples);
}

// The same pruning as WalkStep's, applied to a finished matrix.
SoftMap PruneRows(const SoftMap& m, const DiffusionOptions& options) {
  RowAccumulator row(static_cast<int>(m.cols()));
  RowBuilder out;
  for (int s = 0; s < m.rows(); ++s) {
    for (SoftMap::InnerIterator it(m, s); it; ++it) row.Add(it.col(), it.value());
    row.Emit(options.prune_threshold, options.max_row_nonzeros, out);
  }
  return out.Finish(static_cast<int>(m.rows()), static_cast<int>(m.cols()));
}

double Mass(const SoftMap& m) { return m.nonZeros() == 0 ? 0.0 : m.sum(); }

// Mean number of entries over the rows that have any.
void CountRows(const SoftMap& m, int64_t* rows, int64_t* entries) {
  for (int s = 0; s < m.rows(); ++s) {
    const int64_t n = m.outerIndexPtr()[s + 1] - m.outerIndexPtr()[s];
    if (n > 0) {
      ++*rows;
      *entries += n;
    }
  }
}

double Ratio(int64_t entries, int64_t rows) {
  return rows == 0 ? 0.0 : static_cast<double>(entries) / static_cast<double>(rows);
}

SoftMap NormalizeRows(SoftMap m) {
  for (int s = 0; s < m.rows(); ++s) {
    double mass = 0.0;
    for (SoftMap::InnerIterator it(m, s); it; ++it) mass += it.value();
    if (mass <= 0.0) continue;
    for (SoftMap::InnerIterator it(m, s); it; ++it) it.valueRef() /= mass;
  }
  return m;
}

// w S(W / w) with w = mass / M_b (eq 1's w_bj^(k) S(C_bj^(k))).
absl::StatusOr<SoftMap> ScaledSharpen(const SoftMap& w_times_c, int base_samples,
                                      const SharpeningContext& context,
                                      const SharpeningOptions& options) {
  const double w = Mass(w_times_c) / base_samples;
  if (!(w > 0.0)) return w_times_c;
  CMAPS_ASSIGN_OR_RETURN(SoftMap sharpened, Sharpen(w_times_c / w, context, options));
  return SoftMap(sharpened * w);
}

// DiffuseFromBase's checks of its arguments (see diffusion.h).
absl::Status ValidateDiffusionInput(const ModelGraph& graph,
                                    std::span<const Shape> shapes, int base,
                                    const DiffusionOptions& options) {
  CMAPS_RETURN_IF_ERROR(options.Validate());
  const int n = graph.num_shapes();
  if (static_cast<int>(shapes.size()) != n) {
    return absl::InvalidArgumentError(
        absl::StrCat(shapes.size(), " shapes given for a model graph of ", n, " shapes"));
  }
  if (base < 0 || base >= n) {
    return absl::InvalidArgumentError(
        absl::StrCat("base ", base, " outside [0, ", n, ")"));
  }
  for (const InitialMap& map : graph.maps()) {
    const int ms = shapes[map.source].num_samples();
    const int mt = shapes[map.target].num_samples();
    bool fits = static_cast<int>(map.map.size()) == ms;
    for (size_t s = 0; fits && s < map.map.size(); ++s) {
      fits = map.map[s] == kUnmapped || (map.map[s] >= 0 && map.map[s] < mt);
    }
    if (!fits) {
      return absl::InvalidArgumentError(absl::StrCat(
          "initial map ", map.source, " -> ", map.target,
          " does not fit the sample counts of the shapes (", ms, " -> ", mt, ")"));
    }
  }
  if (!(graph.AverageValence() > 0.0)) {
    return absl::InvalidArgumentError("the model graph has no maps (G = 0)");
  }
  if (shapes[base].num_samples() < 1) {
    return absl::InvalidArgumentError("the base shape has no samples");
  }
  return absl::OkStatus();
}

// Shapes reachable from the base along directed maps: the only ones walks can reach
// (the base itself only when a walk comes back to it).
std::vector<char> ReachableFrom(const ModelGraph& graph, int base) {
  std::vector<char> reachable(graph.num_shapes(), 0);
  std::vector<char> seen(graph.num_shapes(), 0);
  std::vector<int> stack = {base};
  seen[base] = 1;
  while (!stack.empty()) {
    const int i = stack.back();
    stack.pop_back();
    for (const int index : graph.out_maps(i)) {
      const int j = graph.maps()[index].target;
      reachable[j] = 1;
      if (!seen[j]) {
        seen[j] = 1;
        stack.push_back(j);
      }
    }
  }
  return reachable;
}

// One sharpening context base -> i per reachable shape (none without sharpening).
absl::StatusOr<std::vector<std::optional<SharpeningContext>>> MakeContexts(
    std::span<const Shape> shapes, int base, const std::vector<char>& reachable,
    const DiffusionOptions& options, int threads) {
  const int n = static_cast<int>(shapes.size());
  std::vector<std::optional<SharpeningContext>> contexts(n);
  if (!options.sharpen_during && !options.sharpen_after) return contexts;
  const double sigma = options.sigma > 0.0 ? options.sigma : CollectionSigma(shapes);
  std::vector<absl::Status> errors(n);
#pragma omp parallel for schedule(dynamic) num_threads(threads)
  for (int i = 0; i < n; ++i) {
    if (!reachable[i]) continue;
    absl::StatusOr<SharpeningContext> context =
        MakeSharpeningContext(shapes[base], shapes[i], sigma, options.sharpening);
    if (context.ok()) {
      contexts[i] = *std::move(context);
    } else {
      errors[i] = context.status();
    }
  }
  for (int i = 0; i < n; ++i) {
    if (!errors[i].ok()) {
      return absl::Status(errors[i].code(),
                          absl::StrCat("sharpening context ", base, " -> ", i, ": ",
                                       errors[i].message()));
    }
  }
  return contexts;
}

SoftMap Identity(int m) {
  RowBuilder identity;
  for (int s = 0; s < m; ++s) {
    identity.inner.push_back(s);
    identity.values.push_back(1.0);
    identity.outer.push_back(s + 1);
  }
  return identity.Finish(m, m);
}

// What every stage of one diffusion reads.
struct Diffusion {
  const ModelGraph& graph;
  std::span<const Shape> shapes;
  int base = 0;
  int base_samples = 0;  // M_b
  const std::vector<char>& reachable;
  const std::vector<std::optional<SharpeningContext>>& contexts;
  const DiffusionOptions& options;
  int threads = 1;

  int num_shapes() const { return graph.num_shapes(); }
};

// The recursion's matrices, indexed by shape.
struct WalkState {
  WalkState(std::span<const Shape> shapes, int base) {
    const int n = static_cast<int>(shapes.size());
    const int mb = shapes[base].num_samples();
    previous.resize(n);
    for (int i = 0; i < n; ++i) previous[i].resize(mb, shapes[i].num_samples());
    previous[base] = Identity(mb);
    sum = previous;
    sum[base].resize(mb, mb);
    walks.resize(n);
    current.resize(n);
    errors.resize(n);
    norms.resize(n);
    masses.resize(n);
    reached_ever.assign(n, 0);
  }

  std::vector<SoftMap> previous;  // P_j^(k-1); P_b^(0) = I
  std::vector<SoftMap> sum;       // A_i of eq 2 so far
  std::vector<SoftMap> walks;     // W_i^(k)
  std::vector<SoftMap> current;   // P_i^(k)
  std::vector<absl::Status> errors;
  std::vector<double> norms;   // alpha_k ||S(C_bi^(k))||_1 / M_b
  std::vector<double> masses;  // entry sums of W_i^(k)
  std::vector<char> reached_ever;
  double alpha = 1.0;  // alpha_k
  int sharpen_calls = 0;
};

// W_i^(k) for every shape (eq 1) into state.walks, their masses into state.masses.
void ComputeWalks(const Diffusion& d, WalkState& state) {
  // Entries the products will touch: tiny steps run serially, where a thread team's
  // barriers would cost more than the work (notably on a loaded machine).
  int64_t work = 0;
  for (int i = 0; i < d.num_shapes(); ++i) {
    if (!d.reachable[i]) continue;
    for (const int index : d.graph.in_maps(i)) {
      work += state.previous[d.graph.maps()[index].source].nonZeros();
    }
  }
  const bool parallel_step = d.threads > 1 && work > kSerialWork;
#pragma omp parallel for schedule(dynamic) num_threads(d.threads) if (parallel_step)
  for (int i = 0; i < d.num_shapes(); ++i) {
    const int mi = d.shapes[i].num_samples();
    state.masses[i] = 0.0;
    if (!d.reachable[i]) {
      state.walks[i].resize(d.base_samples, mi);
      continue;
    }
    state.walks[i] = WalkStep(state.previous, d.graph, i, d.base_samples, mi, d.options);
    state.masses[i] = Mass(state.walks[i]);
  }
}

// Whether every shape reachable from the base has been reached by now.
bool AllReached(const Diffusion& d, const WalkState& state) {
  for (int i = 0; i < d.num_shapes(); ++i) {
    if (i != d.base && d.reachable[i] && !state.reached_ever[i] &&
        !(state.masses[i] > 0.0)) {
      return false;
    }
  }
  return true;
}

// P_i^(k) = w S(W_i^(k) / w) (or W_i^(k) when !sharpen_now) into state.current, its
// norm into state.norms, and alpha_k P_i^(k) added to A_i. Fails on a sharpening error
// or an overflowed walk mass.
absl::Status SharpenWalks(const Diffusion& d, int k, bool sharpen_now, WalkState& state) {
  int sharpen_calls = 0;
#pragma omp parallel for schedule(dynamic) num_threads(d.threads) \
    reduction(+ : sharpen_calls) if (d.threads > 1 && sharpen_now)
  for (int i = 0; i < d.num_shapes(); ++i) {
    state.norms[i] = 0.0;
    if (!(state.masses[i] > 0.0)) {
      state.current[i] = state.walks[i];
      continue;
    }
    if (sharpen_now) {
      absl::StatusOr<SoftMap> sharpened = ScaledSharpen(
          state.walks[i], d.base_samples, *d.contexts[i], d.options.sharpening);
      ++sharpen_calls;
      if (!sharpened.ok()) {
        state.errors[i] = sharpened.status();
        continue;
      }
      state.current[i] = *std::move(sharpened);
    } else {
      state.current[i] = state.walks[i];
    }
    // alpha_k ||S(C^(k))||_1 / M_b with C^(k) = W^(k) / w^(k), w^(k) = mass / M_b.
    state.norms[i] = state.alpha * Mass(state.current[i]) / state.masses[i];
    if (i != d.base) state.sum[i] += state.alpha * state.current[i];
  }
  state.sharpen_calls += sharpen_calls;
  for (int i = 0; i < d.num_shapes(); ++i) {
    if (!state.errors[i].ok()) {
      return absl::Status(state.errors[i].code(),
                          absl::StrCat("step ", k, ", sharpening ", d.base, " -> ", i,
                                       ": ", state.errors[i].message()));
    }
    if (!std::isfinite(state.masses[i])) {
      return absl::OutOfRangeError(
          absl::StrCat("step ", k, ": the walk mass to shape ", i,
                       " overflowed; the initial weights are too large"));
    }
  }
  return absl::OkStatus();
}

// The statistics of step k, marking the shapes it reached; nullopt when no walk of
// length k exists (hence none longer).
std::optional<DiffusionStepStats> StepStats(const Diffusion& d, int k, WalkState& state) {
  DiffusionStepStats stats;
  stats.k = k;
  stats.alpha = state.alpha;
  int64_t rows = 0, entries = 0, sharp_rows = 0, sharp_entries = 0;
  bool any_walk = false;
  for (int i = 0; i < d.num_shapes(); ++i) {
    if (!(state.masses[i] > 0.0)) continue;
    any_walk = true;
    stats.max_norm = std::max(stats.max_norm, state.norms[i]);
    state.reached_ever[i] = 1;
    if (i == d.base) continue;
    ++stats.reached_shapes;
    CountRows(state.walks[i], &rows, &entries);
    CountRows(state.current[i], &sharp_rows, &sharp_entries);
  }
  if (!any_walk) return std::nullopt;
  stats.mean_row_nonzeros = Ratio(entries, rows);
  stats.mean_row_nonzeros_sharpened = Ratio(sharp_entries, sharp_rows);
  return stats;
}

// Steps k = 1..k_max of eq 1, summing eq 2's A_i into state.sum.
absl::Status RunSteps(const Diffusion& d, WalkState& state, DiffusionResult& result) {
  for (int k = 1; k <= d.options.max_steps; ++k) {
    const Clock::time_point step_start = Clock::now();
    state.alpha *= result.t / k;
    ComputeWalks(d, state);
    // S preserves row masses, so alpha_k ||S(C^(k))||_1 / M_b = alpha_k for every
    // reached shape and whether this step is k_max is known before sharpening. The
    // last term then enters eq 2 unsharpened: its share of the sum is below the k_max
    // threshold, no later step builds on it, and the outer S sharpens it with the rest
    // (saving one of the k_max rounds of sharpening calls).
    const bool all_reached = AllReached(d, state);
    const bool last_step = all_reached && state.alpha < d.options.kmax_threshold;
    CMAPS_RETURN_IF_ERROR(
        SharpenWalks(d, k, d.options.sharpen_during && !last_step, state));
    std::optional<DiffusionStepStats> stats = StepStats(d, k, state);
    if (!stats.has_value()) break;  // no walk of length k, hence none longer
    stats->seconds = std::chrono::duration<double>(Clock::now() - step_start).count();
    result.step_stats.push_back(*stats);
    result.steps = k;
    std::swap(state.previous, state.current);

    if (all_reached && stats->max_norm < d.options.kmax_threshold) break;
    if (k == d.options.max_steps) result.hit_max_steps = true;
  }
  return absl::OkStatus();
}

// Eq 2: the outer S of every A_i, the weights w_bi and the row-normalised soft maps.
absl::Status FinishSoftMaps(const Diffusion& d, WalkState& state,
                            DiffusionResult& result) {
  const int n = d.num_shapes();
  result.soft_maps.assign(n, SoftMap());
  result.weights.assign(n, 0.0);
  int64_t final_work = 0;
  for (int i = 0; i < n; ++i) final_work += state.sum[i].nonZeros();
  const bool parallel_final =
      d.threads > 1 && (d.options.sharpen_after || final_work > kSerialWork);
  int sharpen_calls = 0;
#pragma omp parallel for schedule(dynamic) num_threads(d.threads) \
    reduction(+ : sharpen_calls) if (parallel_final)
  for (int i = 0; i < n; ++i) {
    if (i == d.base) continue;
    SoftMap output = PruneRows(state.sum[i], d.options);
    if (d.options.sharpen_after && d.reachable[i] && Mass(output) > 0.0) {
      absl::StatusOr<SoftMap> sharpened =
          ScaledSharpen(output, d.base_samples, *d.contexts[i], d.options.sharpening);
      ++sharpen_calls;
      if (!sharpened.ok()) {
        state.errors[i] = sharpened.status();
        continue;
      }
      output = *std::move(sharpened);
    }
    result.weights[i] = Mass(output) / d.base_samples;
    result.soft_maps[i] = NormalizeRows(std::move(output));
  }
  state.sharpen_calls += sharpen_calls;
  result.sharpen_calls = state.sharpen_calls;
  for (int i = 0; i < n; ++i) {
    if (!state.errors[i].ok()) {
      return absl::Status(state.errors[i].code(),
                          absl::StrCat("final sharpening ", d.base, " -> ", i, ": ",
                                       state.errors[i].message()));
    }
  }
  return absl::OkStatus();
}

// Unreached shapes, empty rows and the mean row size of the output soft maps.
void SummarizeOutput(int base_samples, DiffusionResult& result) {
  int64_t rows = 0, entries = 0;
  for (int i = 0; i < static_cast<int>(result.soft_maps.size()); ++i) {
    if (i == result.base) continue;
    if (result.soft_maps[i].nonZeros() == 0) ++result.unreached_shapes;
    int64_t shape_rows = 0;
    CountRows(result.soft_maps[i], &shape_rows, &entries);
    rows += shape_rows;
    result.empty_rows += base_samples - shape_rows;
  }
  result.mean_row_nonzeros = Ratio(entries, rows);
}

}  // namespace

absl::Status DiffusionOptions::Validate() const {
  if (!(t_scale > 0.0) || !std::isfinite(t_scale)) {
    return absl::InvalidArgumentError(
        absl::StrCat("t_scale must be positive and finite, got ", t_scale));
  }
  if (!(kmax_threshold > 0.0) || !std::isfinite(kmax_threshold)) {
    return absl::InvalidArgumentError(
        absl::StrCat("kmax_threshold must be positive and finite, got ", kmax_threshold));
  }
  if (max_steps < 1 || max_steps > 1000) {
    return absl::InvalidArgumentError(
        absl::StrCat("max_steps must be in [1, 1000], got ", max_steps));
  }
  if (!(prune_threshold >= 0.0 && prune_threshold < 1.0)) {
    return absl::InvalidArgumentError(
        absl::StrCat("prune_threshold must be in [0, 1), got ", prune_threshold));
  }
  if (max_row_nonzeros < 0) {
    return absl::InvalidArgumentError(
        absl::StrCat("max_row_nonzeros must be >= 0, got ", max_row_nonzeros));
  }
  if (!(sigma >= 0.0) || !std::isfinite(sigma)) {
    return absl::InvalidArgumentError(
        absl::StrCat("sigma must be >= 0 and finite (0: CollectionSigma), got ", sigma));
  }
  if (num_threads < 0) {
    return absl::InvalidArgumentError(
        absl::StrCat("num_threads must be >= 0, got ", num_threads));
  }
  if (sharpen_during || sharpen_after) {
    if (absl::Status status = sharpening.Validate(); !status.ok()) {
      return absl::InvalidArgumentError(absl::StrCat("sharpening: ", status.message()));
    }
  }
  return absl::OkStatus();
}

std::string DiffusionResult::BriefReport() const {
  const int others = std::max(0, static_cast<int>(soft_maps.size()) - 1);
  return absl::StrFormat(
      "diffusion from base %d: k_max %d%s, G %.3g, t %.3g, reached %d of %d shapes, "
      "nonzeros/row %.2f, %d empty rows, %d sharpen calls, %d threads, %.3f s",
      base, steps, hit_max_steps ? " (max_steps)" : "", average_valence, t,
      others - unreached_shapes, others, mean_row_nonzeros, empty_rows, sharpen_calls,
      num_threads, seconds);
}

std::string DiffusionResult::FullReport() const {
  std::string report = BriefReport();
  for (const DiffusionStepStats& s : step_stats) {
    absl::StrAppendFormat(&report,
                          "\n  k %2d: alpha %-10.4g reached %3d, nonzeros/row %.2f -> "
                          "%.2f, norm %.4g, %.3f s",
                          s.k, s.alpha, s.reached_shapes, s.mean_row_nonzeros,
                          s.mean_row_nonzeros_sharpened, s.max_norm, s.seconds);
  }
  return report;
}

absl::StatusOr<DiffusionResult> DiffuseFromBase(const ModelGraph& graph,
                                                std::span<const Shape> shapes, int base,
                                                const DiffusionOptions& options) {
  const Clock::time_point start = Clock::now();
  CMAPS_RETURN_IF_ERROR(ValidateDiffusionInput(graph, shapes, base, options));
  DiffusionResult result;
  result.base = base;
  result.average_valence = graph.AverageValence();
  result.t = options.t_scale / result.average_valence;
  result.num_threads =
      options.num_threads > 0 ? options.num_threads : omp_get_max_threads();

  const std::vector<char> reachable = ReachableFrom(graph, base);
  CMAPS_ASSIGN_OR_RETURN(
      const std::vector<std::optional<SharpeningContext>> contexts,
      MakeContexts(shapes, base, reachable, options, result.num_threads));
  WalkState state(shapes, base);
  Diffusion diffusion{graph,     shapes,   base,    shapes[base].num_samples(),
                      reachable, contexts, options, result.num_threads};
  CMAPS_RETURN_IF_ERROR(RunSteps(diffusion, state, result));
  CMAPS_RETURN_IF_ERROR(FinishSoftMaps(diffusion, state, result));
  SummarizeOutput(diffusion.base_samples, result);
  result.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  return result;
}

}  // namespace cmaps
