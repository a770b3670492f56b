// The sharpening operator S (Sec. 3.2, eqs 3-7) by the climbing method.
//
// Variables: for every source sample s and every t with C(s,t) > 0, the flows
// g_s^{t->t'} for t' in {t} U kNN_T(t) form one scaled simplex (eq 4:
// sum_t' g_s^{t->t'} = C(s,t), g >= 0); C_hat(s,t') = sum_t g_s^{t->t'} (eq 3). The
// candidate support Omega(s) of C_hat(s,.) is the union of these 1-rings, fixed for the
// whole climb. F (eq 6) only couples different source samples, so dF/dg_s^{t->t'} =
// dF/dC_hat(s,t') and F is affine in every simplex: its maximum over the product of
// simplices is attained at a vertex (each (s,t) sends all its mass to one t').
//
// Each iteration evaluates the gradient of F over the live support (entries of C_hat
// that are not exactly zero; see internal/neighbor_objective.h) and applies the
// Baum-Eagon transform to all simplices at once (internal/climbing.h), which never
// decreases F; by default to the gradient raised to climb_exponent (an accelerated step
// outside the guarantee, so a step that lowers F is redone plainly). Optional active-set
// pruning zeroes flows that have become negligible so that later iterations are cheaper;
// a step whose pruning lowered F is redone without it. The final pruning of tiny entries
// of C_hat (prune_threshold) is the only step that may lower F, by at most the
// contribution of the dropped mass; when the result ends below F(C) itself, C is returned
// (keep_better_input).
#include "cmaps/sync/sharpening.h"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <span>

#include "absl/strings/str_format.h"
#include "cmaps/base/status_macros.h"
#include "sync/internal/climbing.h"
#include "sync/internal/neighbor_objective.h"

namespace cmaps {

namespace si = sync_internal;

absl::Status SharpeningOptions::Validate() const {
  if (source_neighbors < 1) {
    return absl::InvalidArgumentError("source_neighbors must be at least 1");
  }
  if (target_neighbors < 0) {
    return absl::InvalidArgumentError("target_neighbors must be non-negative");
  }
  if (max_iterations < 0) {
    return absl::InvalidArgumentError("max_iterations must be non-negative");
  }
  if (!(relative_tolerance >= 0.0) || !std::isfinite(relative_tolerance)) {
    return absl::InvalidArgumentError("relative_tolerance must be finite and >= 0");
  }
  if (!(prune_threshold >= 0.0 && prune_threshold < 1.0)) {
    return absl::InvalidArgumentError("prune_threshold must be in [0, 1)");
  }
  if (!(climb_exponent >= 1.0 && climb_exponent <= 16.0)) {
    return absl::InvalidArgumentError("climb_exponent must be in [1, 16]");
  }
  if (!(active_threshold >= 0.0 && active_threshold < 1.0)) {
    return absl::InvalidArgumentError("active_threshold must be in [0, 1)");
  }
  if (start == SharpeningStart::kSelfLoop &&
      !(self_loop_share > 0.0 && self_loop_share < 1.0)) {
    return absl::InvalidArgumentError("self_loop_share must be in (0, 1)");
  }
  if (num_threads < 0) return absl::InvalidArgumentError("num_threads must be >= 0");
  return absl::OkStatus();
}

std::string SharpeningSummary::BriefReport() const {
  return absl::StrFormat(
      "sharpening: %d iterations%s, F %.6g -> %.6g (input %.6g, pruned %.6g), "
      "nonzeros/row %.2f -> %.2f%s, %.3f s",
      iterations, converged ? " (converged)" : "", initial_objective, final_objective,
      input_objective, pruned_objective, mean_row_nonzeros_before,
      mean_row_nonzeros_after, returned_input ? " (input kept)" : "", seconds);
}

namespace {

absl::Status ValidateShapeForSharpening(const Shape* shape, const char* which) {
  if (shape == nullptr) {
    return absl::InvalidArgumentError(absl::StrFormat("%s shape is null", which));
  }
  const Eigen::Index m = shape->distances.rows();
  if (m < 1 || shape->distances.cols() != m ||
      static_cast<Eigen::Index>(shape->samples.size()) != m) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "%s shape: distances must be M x M with M = number of samples >= 1 (got %d x "
        "%d, %d samples)",
        which, shape->distances.rows(), shape->distances.cols(), shape->samples.size()));
  }
  return absl::OkStatus();
}

// The 1-ring of t in the target: t itself first (the self loop), then its neighbours.
int RingSize(const KnnGraph& knn, int t) {
  return 1 + static_cast<int>(knn.neighbors(t).size());
}

int RingMember(const KnnGraph& knn, int t, int i) {
  return i == 0 ? t : knn.neighbors(t)[i - 1];
}

// The flows of eqs 3-4 for every row, and the candidate supports Omega(s).
struct FlowProblem {
  int num_rows = 0;
  std::vector<double> row_mass;            // sum_t C(s,t)
  std::vector<int64_t> row_group_offsets;  // groups of row s: [offsets[s], offsets[s+1])
  std::vector<int64_t> group_offsets;      // flows of group k: [offsets[k], offsets[k+1])
  std::vector<double> group_mass;          // C(s,t) of group k
  si::SparseRows omega;                    // Omega(s) with C_hat(s,.) in values
  std::vector<int> flow_local;  // position of the flow's t' in Omega(s), row-local
  std::vector<double> flow;     // g
};

// True for the rows with mass none of whose source neighbours has mass: F does not
// depend on them at all, so their flows stay on the self loops (C_hat = C) instead of
// being spread by the start and never sharpened again (a partial map's lone rows).
std::vector<bool> IsolatedRows(const SoftMap& soft_map, const si::SourceEdges& edges) {
  const int m = static_cast<int>(soft_map.rows());
  std::vector<bool> has_mass(m, false);
  for (int s = 0; s < m; ++s) {
    for (SoftMap::InnerIterator it(soft_map, s); it; ++it) {
      if (it.value() > 0.0) has_mass[s] = true;
    }
  }
  std::vector<bool> isolated = has_mass;
  for (size_t e = 0; e < edges.upper.size(); ++e) {
    const int a = edges.lower[e];
    const int b = edges.upper[e];
    if (has_mass[a] && has_mass[b]) isolated[a] = isolated[b] = false;
  }
  return isolated;
}

FlowProblem BuildFlowProblem(const SoftMap& soft_map, const KnnGraph& target_knn,
                             const si::SourceEdges& edges,
                             const SharpeningOptions& options) {
  FlowProblem p;
  p.num_rows = static_cast<int>(soft_map.rows());
  p.row_mass.assign(p.num_rows, 0.0);
  const std::vector<bool> isolated = IsolatedRows(soft_map, edges);
  p.row_group_offsets.push_back(0);
  p.group_offsets.push_back(0);
  std::vector<int> ring_ids;
  std::vector<int> sorted;
  std::vector<int> slot_of_target(static_cast<size_t>(soft_map.cols()), -1);
  for (int s = 0; s < p.num_rows; ++s) {
    ring_ids.clear();
    const int64_t first_group = static_cast<int64_t>(p.group_mass.size());
    for (SoftMap::InnerIterator it(soft_map, s); it; ++it) {
      if (!(it.value() > 0.0)) continue;
      const int t = static_cast<int>(it.col());
      p.row_mass[s] += it.value();
      p.group_mass.push_back(it.value());
      const int ring = RingSize(target_knn, t);
      for (int i = 0; i < ring; ++i) ring_ids.push_back(RingMember(target_knn, t, i));
      p.group_offsets.push_back(p.group_offsets.back() + ring);
    }
    p.row_group_offsets.push_back(static_cast<int64_t>(p.group_mass.size()));
    // Omega(s): sorted union of the rings; each flow remembers its slot.
    sorted.clear();
    for (int id : ring_ids) {
      if (slot_of_target[id] < 0) {
        slot_of_target[id] = 0;
        sorted.push_back(id);
      }
    }
    std::sort(sorted.begin(), sorted.end());
    for (size_t i = 0; i < sorted.size(); ++i)
      slot_of_target[sorted[i]] = static_cast<int>(i);
    p.omega.ids.insert(p.omega.ids.end(), sorted.begin(), sorted.end());
    p.omega.offsets.push_back(static_cast<int64_t>(p.omega.ids.size()));
    for (int id : ring_ids) p.flow_local.push_back(slot_of_target[id]);
    for (int id : sorted) slot_of_target[id] = -1;
    // Initial flows (SharpeningStart).
    for (int64_t k = first_group; k < p.row_group_offsets.back(); ++k) {
      const int64_t ring = p.group_offsets[k + 1] - p.group_offsets[k];
      const double mass = p.group_mass[k];
      if (isolated[s]) {
        p.flow.push_back(mass);
        for (int64_t i = 1; i < ring; ++i) p.flow.push_back(0.0);
      } else if (options.start == SharpeningStart::kUniform || ring == 1) {
        for (int64_t i = 0; i < ring; ++i) p.flow.push_back(mass / ring);
      } else {
        p.flow.push_back(mass * options.self_loop_share);
        for (int64_t i = 1; i < ring; ++i) {
          p.flow.push_back(mass * (1.0 - options.self_loop_share) / (ring - 1));
        }
      }
    }
  }
  p.omega.values.assign(p.omega.ids.size(), 0.0);
  return p;
}

// C_hat(s, .) = J_out g_s (eq 5), into p.omega.values.
void ComputeChat(FlowProblem& p, int threads) {
#pragma omp parallel for schedule(dynamic, 16) \
    num_threads(threads) if (p.flow.size() >= 65536)
  for (int s = 0; s < p.num_rows; ++s) {
    double* chat = p.omega.values.data() + p.omega.offsets[s];
    std::fill(chat, chat + p.omega.size(s), 0.0);
    for (int64_t k = p.row_group_offsets[s]; k < p.row_group_offsets[s + 1]; ++k) {
      for (int64_t f = p.group_offsets[k]; f < p.group_offsets[k + 1]; ++f) {
        chat[p.flow_local[f]] += p.flow[f];
      }
    }
  }
}

// The entries of C_hat that are not exactly zero, and for every slot of Omega its
// position among them (-1 when dead). Zero entries contribute nothing to F or to the
// gradient of live flows, so skipping them is exact.
struct LiveSupport {
  si::SparseRows rows;
  std::vector<int64_t> slot_to_live;
};

LiveSupport ExtractLive(const FlowProblem& p) {
  LiveSupport live;
  live.slot_to_live.assign(p.omega.ids.size(), -1);
  for (int s = 0; s < p.num_rows; ++s) {
    for (int64_t i = p.omega.offsets[s]; i < p.omega.offsets[s + 1]; ++i) {
      if (p.omega.values[i] == 0.0) continue;
      live.slot_to_live[i] = static_cast<int64_t>(live.rows.ids.size());
      live.rows.ids.push_back(p.omega.ids[i]);
      live.rows.values.push_back(p.omega.values[i]);
    }
    live.rows.offsets.push_back(static_cast<int64_t>(live.rows.ids.size()));
  }
  return live;
}

// F at the current flows, and dF/dC_hat on every slot of Omega (0 on dead slots).
double EvaluateAtFlows(FlowProblem& p, const si::SourceEdges& edges,
                       const SharpeningContext& context, int threads,
                       std::vector<double>& slot_gradient) {
  ComputeChat(p, threads);
  const LiveSupport live = ExtractLive(p);
  std::vector<double> live_gradient;
  const double objective =
      si::EvaluateNeighborObjective(live.rows, edges, context.target->distances,
                                    context.sigma, threads, &live_gradient);
  slot_gradient.assign(p.omega.ids.size(), 0.0);
  for (size_t i = 0; i < slot_gradient.size(); ++i) {
    if (live.slot_to_live[i] >= 0) slot_gradient[i] = live_gradient[live.slot_to_live[i]];
  }
  return objective;
}

// One Baum-Eagon step on every simplex from `slot_gradient`, optionally followed by
// the active-set pruning. Returns the number of flows zeroed by the pruning.
int64_t ClimbStep(FlowProblem& p, const std::vector<double>& slot_gradient,
                  double active_threshold, int threads) {
  int64_t zeroed = 0;
#pragma omp parallel for schedule(dynamic, 16) num_threads(threads) \
    reduction(+ : zeroed) if (p.flow.size() >= 65536)
  for (int s = 0; s < p.num_rows; ++s) {
    std::span<const double> gradient(slot_gradient.data() + p.omega.offsets[s],
                                     static_cast<size_t>(p.omega.size(s)));
    for (int64_t k = p.row_group_offsets[s]; k < p.row_group_offsets[s + 1]; ++k) {
      const int64_t begin = p.group_offsets[k];
      const size_t size = static_cast<size_t>(p.group_offsets[k + 1] - begin);
      std::span<double> x(p.flow.data() + begin, size);
      si::BaumEagonStepIndexed(x, {p.flow_local.data() + begin, size}, gradient,
                               p.group_mass[k]);
      if (active_threshold > 0.0) {
        zeroed +=
            si::PruneSimplex(x, p.group_mass[k], active_threshold * p.group_mass[k]);
      }
    }
  }
  return zeroed;
}

// Drops the flows that are exactly zero (pruned, or never used by an isolated row)
// from the arrays, so that later steps do not visit them; a zero flow would stay zero
// under the multiplicative update anyway, so this changes no value. Every simplex
// keeps at least one flow (its mass is positive).
void CompactFlows(FlowProblem& p) {
  int64_t write = 0;
  int64_t group_begin = 0;
  for (size_t k = 0; k + 1 < p.group_offsets.size(); ++k) {
    const int64_t begin = group_begin;
    const int64_t end = p.group_offsets[k + 1];
    group_begin = end;
    for (int64_t f = begin; f < end; ++f) {
      if (p.flow[f] == 0.0) continue;
      p.flow[write] = p.flow[f];
      p.flow_local[write] = p.flow_local[f];
      ++write;
    }
    p.group_offsets[k + 1] = write;
  }
  p.flow.resize(write);
  p.flow_local.resize(write);
}

si::SparseRows RowsOf(const SoftMap& soft_map) {
  si::SparseRows rows;
  for (int s = 0; s < soft_map.rows(); ++s) {
    for (SoftMap::InnerIterator it(soft_map, s); it; ++it) {
      if (it.value() == 0.0) continue;
      rows.ids.push_back(static_cast<int>(it.col()));
      rows.values.push_back(it.value());
    }
    rows.offsets.push_back(static_cast<int64_t>(rows.ids.size()));
  }
  return rows;
}

double MeanRowNonzeros(const si::SparseRows& rows) {
  int64_t nonzero_rows = 0;
  for (int s = 0; s < rows.num_rows(); ++s) nonzero_rows += rows.size(s) > 0 ? 1 : 0;
  return nonzero_rows == 0 ? 0.0 : static_cast<double>(rows.ids.size()) / nonzero_rows;
}

// Drops entries of C_hat below prune_threshold times the row's mass (the largest entry
// of a row is always kept) and rescales each row back to its input mass.
si::SparseRows PruneRows(const FlowProblem& p, double prune_threshold,
                         double* dropped_mass) {
  si::SparseRows out;
  *dropped_mass = 0.0;
  for (int s = 0; s < p.num_rows; ++s) {
    const int64_t begin = p.omega.offsets[s];
    const int64_t end = p.omega.offsets[s + 1];
    const double mass = p.row_mass[s];
    const int64_t row_begin = static_cast<int64_t>(out.ids.size());
    if (end > begin && mass > 0.0) {
      const int64_t largest =
          std::max_element(p.omega.values.begin() + begin, p.omega.values.begin() + end) -
          p.omega.values.begin();
      double kept = 0.0;
      for (int64_t i = begin; i < end; ++i) {
        const double value = p.omega.values[i];
        if (value <= 0.0) continue;
        if (i != largest && value < prune_threshold * mass) {
          *dropped_mass += value;
          continue;
        }
        out.ids.push_back(p.omega.ids[i]);
        out.values.push_back(value);
        kept += value;
      }
      const double scale = mass / kept;
      for (size_t i = row_begin; i < out.values.size(); ++i) out.values[i] *= scale;
    }
    out.offsets.push_back(static_cast<int64_t>(out.ids.size()));
  }
  return out;
}

SoftMap ToMatrix(const si::SparseRows& rows, Eigen::Index cols) {
  SoftMap result(rows.num_rows(), cols);
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(rows.ids.size());
  for (int s = 0; s < rows.num_rows(); ++s) {
    for (int64_t i = rows.offsets[s]; i < rows.offsets[s + 1]; ++i) {
      triplets.emplace_back(s, rows.ids[i], rows.values[i]);
    }
  }
  result.setFromTriplets(triplets.begin(), triplets.end());
  result.makeCompressed();
  return result;
}

}  // namespace

absl::StatusOr<SharpeningContext> MakeSharpeningContext(
    const Shape& source, const Shape& target, double sigma,
    const SharpeningOptions& options) {
  CMAPS_RETURN_IF_ERROR(options.Validate());
  for (const Shape* shape : {&source, &target}) {
    CMAPS_RETURN_IF_ERROR(
        ValidateShapeForSharpening(shape, shape == &source ? "source" : "target"));
    if (!shape->distances.allFinite()) {
      return absl::InvalidArgumentError("shape distances must be finite");
    }
  }
  if (!(sigma > 0.0) || !std::isfinite(sigma)) {
    return absl::InvalidArgumentError("sigma must be positive and finite");
  }
  SharpeningContext context;
  context.source = &source;
  context.target = &target;
  context.source_knn = KnnGraph(source.distances, options.source_neighbors);
  context.target_knn = KnnGraph(target.distances, options.target_neighbors);
  context.sigma = sigma;
  return context;
}

absl::Status ValidateSharpeningInput(const SoftMap& soft_map,
                                     const SharpeningContext& context) {
  CMAPS_RETURN_IF_ERROR(ValidateShapeForSharpening(context.source, "source"));
  CMAPS_RETURN_IF_ERROR(ValidateShapeForSharpening(context.target, "target"));
  const int source_size = context.source->num_samples();
  const int target_size = context.target->num_samples();
  if (context.source_knn.num_points() != source_size ||
      context.target_knn.num_points() != target_size) {
    return absl::InvalidArgumentError("kNN graphs do not match the shapes' samples");
  }
  if (!(context.sigma > 0.0) || !std::isfinite(context.sigma)) {
    return absl::InvalidArgumentError("sigma must be positive and finite");
  }
  if (soft_map.rows() != source_size || soft_map.cols() != target_size) {
    return absl::InvalidArgumentError(
        absl::StrFormat("soft map is %d x %d, expected %d x %d", soft_map.rows(),
                        soft_map.cols(), source_size, target_size));
  }
  for (int s = 0; s < soft_map.outerSize(); ++s) {
    for (SoftMap::InnerIterator it(soft_map, s); it; ++it) {
      if (!(it.value() >= 0.0) || !std::isfinite(it.value())) {
        return absl::InvalidArgumentError(
            absl::StrFormat("soft map entry (%d, %d) = %g is not finite and non-negative",
                            s, it.col(), it.value()));
      }
    }
  }
  return absl::OkStatus();
}

double SharpeningObjective(const SoftMap& soft_map, const SharpeningContext& context) {
  if (!ValidateSharpeningInput(soft_map, context).ok()) return std::nan("");
  const si::SourceEdges edges =
      si::BuildSourceEdges(context.source_knn, context.source->distances);
  return si::EvaluateNeighborObjective(RowsOf(soft_map), edges, context.target->distances,
                                       context.sigma,
                                       /*num_threads=*/0, /*gradient=*/nullptr);
}

absl::StatusOr<SoftMap> Sharpen(const SoftMap& soft_map, const SharpeningContext& context,
                                const SharpeningOptions& options,
                                SharpeningSummary* summary) {
  const auto start_time = std::chrono::steady_clock::now();
  SharpeningSummary local_summary;
  SharpeningSummary& out = summary != nullptr ? *summary : local_summary;
  out = SharpeningSummary();
  CMAPS_RETURN_IF_ERROR(options.Validate());
  CMAPS_RETURN_IF_ERROR(ValidateSharpeningInput(soft_map, context));

  const int threads =
      options.num_threads > 0 ? options.num_threads : omp_get_max_threads();
  const si::SourceEdges edges =
      si::BuildSourceEdges(context.source_knn, context.source->distances);
  const si::SparseRows input_rows = RowsOf(soft_map);
  out.mean_row_nonzeros_before = MeanRowNonzeros(input_rows);
  out.input_objective = si::EvaluateNeighborObjective(
      input_rows, edges, context.target->distances, context.sigma, threads, nullptr);

  FlowProblem problem = BuildFlowProblem(soft_map, context.target_knn, edges, options);
  CompactFlows(problem);  // isolated rows: only their self loops
  std::vector<double> gradient;
  double objective = EvaluateAtFlows(problem, edges, context, threads, gradient);
  out.initial_objective = objective;
  out.objective_trace.push_back(objective);

  bool pruning = options.active_threshold > 0.0;
  double exponent = options.climb_exponent;
  std::vector<double> previous_flow;
  std::vector<double> powered;
  for (int iteration = 0; iteration < options.max_iterations; ++iteration) {
    if (pruning || exponent != 1.0) previous_flow = problem.flow;
    const std::vector<double>* step_gradient = &gradient;
    if (exponent != 1.0) {
      powered.resize(gradient.size());
      if (exponent == 4.0) {  // the default: two squarings instead of a pow call each
        for (size_t i = 0; i < gradient.size(); ++i) {
          const double square = gradient[i] * gradient[i];
          powered[i] = square * square;
        }
      } else {
        for (size_t i = 0; i < gradient.size(); ++i) {
          powered[i] = std::pow(gradient[i], exponent);
        }
      }
      step_gradient = &powered;
    }
    const int64_t zeroed = ClimbStep(problem, *step_gradient,
                                     pruning ? options.active_threshold : 0.0, threads);
    std::vector<double> next_gradient;
    double next = EvaluateAtFlows(problem, edges, context, threads, next_gradient);
    if ((zeroed > 0 || exponent != 1.0) && next < objective) {
      // The pruning or the accelerated step lowered F: redo this step as a plain
      // Baum-Eagon step (monotone) and climb plainly from here on.
      if (zeroed > 0) ++out.rejected_prunings;
      if (exponent != 1.0) ++out.rejected_accelerations;
      pruning = false;
      exponent = 1.0;
      problem.flow = previous_flow;
      ClimbStep(problem, gradient, 0.0, threads);
      next = EvaluateAtFlows(problem, edges, context, threads, next_gradient);
    }
    if (zeroed > 0 && pruning) CompactFlows(problem);
    gradient = std::move(next_gradient);
    out.iterations = iteration + 1;
    out.objective_trace.push_back(next);
    const double gain = next - objective;
    objective = next;
    if (gain <= options.relative_tolerance * std::abs(objective)) {
      out.converged = true;
      break;
    }
  }
  out.final_objective = objective;

  // EvaluateAtFlows left C_hat of the last accepted flows in problem.omega.values.
  const si::SparseRows pruned =
      PruneRows(problem, options.prune_threshold, &out.pruned_mass);
  out.mean_row_nonzeros_after = MeanRowNonzeros(pruned);
  out.pruned_objective = si::EvaluateNeighborObjective(
      pruned, edges, context.target->distances, context.sigma, threads, nullptr);
  SoftMap result;
  if (options.keep_better_input && out.pruned_objective < out.input_objective) {
    out.returned_input = true;
    out.pruned_mass = 0.0;
    out.mean_row_nonzeros_after = out.mean_row_nonzeros_before;
    result = soft_map;
    result.prune(0.0);  // drop explicit zeros, as the other branch does
  } else {
    result = ToMatrix(pruned, soft_map.cols());
  }
  out.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time)
          .count();
  return result;
}

}  // namespace cmaps
