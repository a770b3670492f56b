// Joint point-to-point map optimisation (Sec. 4, eqs 8-13): input checks, candidate
// selection, and the climb / round / ICM pipeline (see joint_optimization.h).
#include "cmaps/sync/joint_optimization.h"

#include <chrono>
#include <cmath>
#include <utility>

#include "absl/strings/str_format.h"
#include "cmaps/base/status_macros.h"
#include "sync/internal/joint_candidates.h"
#include "sync/internal/joint_problem.h"
#include "sync/internal/joint_solver.h"

namespace cmaps {
namespace {

using sync_internal::JointCandidates;

bool IsFinite(double v) { return std::isfinite(v); }

absl::Status CheckCollection(const ModelGraph& initial, std::span<const Shape> shapes,
                             int base, double sigma,
                             const JointOptimizationOptions& options) {
  CMAPS_RETURN_IF_ERROR(options.Validate());
  const int n = static_cast<int>(shapes.size());
  if (n == 0) return absl::InvalidArgumentError("joint optimisation: no shapes");
  if (initial.num_shapes() != n) {
    return absl::InvalidArgumentError(
        absl::StrFormat("joint optimisation: model graph has %d shapes, %d given",
                        initial.num_shapes(), n));
  }
  if (base < 0 || base >= n) {
    return absl::InvalidArgumentError(
        absl::StrFormat("joint optimisation: base %d out of range [0, %d)", base, n));
  }
  if (!IsFinite(sigma) || !(sigma > 0.0)) {
    return absl::InvalidArgumentError("joint optimisation: sigma must be finite and > 0");
  }
  for (int i = 0; i < n; ++i) {
    const Shape& shape = shapes[i];
    const int m = shape.num_samples();
    if (m < 1 || shape.distances.rows() != m || shape.distances.cols() != m) {
      return absl::InvalidArgumentError(absl::StrFormat(
          "joint optimisation: shape %d has %d samples and a %dx%d distance matrix", i, m,
          shape.distances.rows(), shape.distances.cols()));
    }
    if (!shape.distances.allFinite()) {
      return absl::InvalidArgumentError(
          absl::StrFormat("joint optimisation: shape %d has non-finite distances", i));
    }
  }
  for (const InitialMap& map : initial.maps()) {
    if (map.source < 0 || map.source >= n || map.target < 0 || map.target >= n ||
        map.source == map.target) {
      return absl::InvalidArgumentError("joint optimisation: bad initial map endpoints");
    }
    if (!IsFinite(map.weight) || map.weight < 0.0) {
      return absl::InvalidArgumentError("joint optimisation: bad initial map weight");
    }
    const int target_size = shapes[map.target].num_samples();
    if (static_cast<int>(map.map.size()) != shapes[map.source].num_samples()) {
      return absl::InvalidArgumentError(absl::StrFormat(
          "joint optimisation: initial map %d->%d has %d entries, shape has %d samples",
          map.source, map.target, map.map.size(), shapes[map.source].num_samples()));
    }
    for (const int t : map.map) {
      if (t != kUnmapped && (t < 0 || t >= target_size)) {
        return absl::InvalidArgumentError(absl::StrFormat(
            "joint optimisation: initial map %d->%d has image %d out of range",
            map.source, map.target, t));
      }
    }
  }
  return absl::OkStatus();
}

absl::Status CheckPointMap(const PointMap& map, int size, int target_size,
                           const char* what, int shape) {
  if (static_cast<int>(map.size()) != size) {
    return absl::InvalidArgumentError(
        absl::StrFormat("joint objective: %s of shape %d has %d entries, expected %d",
                        what, shape, map.size(), size));
  }
  for (const int t : map) {
    if (t != kUnmapped && (t < 0 || t >= target_size)) {
      return absl::InvalidArgumentError(absl::StrFormat(
          "joint objective: %s of shape %d has image %d out of range", what, shape, t));
    }
  }
  return absl::OkStatus();
}

sync_internal::JointProblemSetup MakeSetup(const ModelGraph& initial,
                                           std::span<const Shape> shapes, int base,
                                           double sigma,
                                           const JointOptimizationOptions& options) {
  sync_internal::JointProblemSetup setup;
  setup.initial = &initial;
  setup.shapes = shapes;
  setup.base = base;
  setup.radius = options.alignment_radius_sigmas * sigma;
  setup.lambda = options.lambda;
  setup.mu = options.mu;
  setup.neighbors = options.neighbors;
  setup.normalize_regularization = options.normalize_regularization;
  return setup;
}

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

absl::Status JointOptimizationOptions::Validate() const {
  auto bad = [](const char* what) {
    return absl::InvalidArgumentError(
        absl::StrFormat("JointOptimizationOptions: %s", what));
  };
  if (!IsFinite(lambda) || lambda < 0.0) return bad("lambda must be finite and >= 0");
  if (!IsFinite(mu) || mu < 0.0) return bad("mu must be finite and >= 0");
  if (!(delta >= 0.0 && delta < 1.0)) return bad("delta must be in [0, 1)");
  if (!IsFinite(alignment_radius_sigmas) || alignment_radius_sigmas < 0.0) {
    return bad("alignment_radius_sigmas must be finite and >= 0");
  }
  if (neighbors < 1 || neighbors > 1024) return bad("neighbors must be in [1, 1024]");
  if (max_iterations < 0 || max_iterations > 100000) {
    return bad("max_iterations must be in [0, 100000]");
  }
  if (!IsFinite(relative_tolerance) || relative_tolerance < 0.0) {
    return bad("relative_tolerance must be finite and >= 0");
  }
  if (max_candidates < 1 || max_candidates > 4096) {
    return bad("max_candidates must be in [1, 4096]");
  }
  if (fallback_candidates < 1 || fallback_candidates > max_candidates) {
    return bad("fallback_candidates must be in [1, max_candidates]");
  }
  if (max_icm_sweeps < 0 || max_icm_sweeps > 10000) {
    return bad("max_icm_sweeps must be in [0, 10000]");
  }
  return absl::OkStatus();
}

std::string JointOptimizationSummary::BriefReport() const {
  return absl::StrFormat(
      "joint maps: %d shapes, %d rows, %.2f candidates/row; fallbacks X %d+%d Y %d+%d "
      "(soft+neighbour), capped %d; climbing %d it F %.6g -> %.6g; rounded %.6g; "
      "ICM %d sweeps %d changes -> %.6g (align %.4g, nb %.4g, reg %.4g); "
      "%.3f + %.3f + %.3f s",
      num_shapes, num_rows,
      num_rows > 0 ? static_cast<double>(num_candidates) / num_rows : 0.0,
      x_rows_soft_fallback, x_rows_neighbor_fallback, y_rows_soft_fallback,
      y_rows_neighbor_fallback, rows_capped, iterations, relaxed_initial, relaxed_final,
      rounded.total, icm_sweeps, icm_changes, final_terms.total, final_terms.align(),
      final_terms.neighbors, final_terms.regularization, setup_seconds, climbing_seconds,
      icm_seconds);
}

absl::StatusOr<BaseMaps> OptimizeJointMaps(const ModelGraph& initial,
                                           std::span<const Shape> shapes, int base,
                                           const std::vector<SoftMap>& soft_maps,
                                           double sigma,
                                           const JointOptimizationOptions& options,
                                           JointOptimizationSummary* summary) {
  const auto start = std::chrono::steady_clock::now();
  CMAPS_RETURN_IF_ERROR(CheckCollection(initial, shapes, base, sigma, options));
  const int n = static_cast<int>(shapes.size());
  if (static_cast<int>(soft_maps.size()) != n) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "joint optimisation: %d soft maps for %d shapes", soft_maps.size(), n));
  }
  const int base_size = shapes[base].num_samples();
  for (int i = 0; i < n; ++i) {
    if (i == base) continue;
    const SoftMap& c = soft_maps[i];
    if (c.rows() != base_size || c.cols() != shapes[i].num_samples()) {
      return absl::InvalidArgumentError(absl::StrFormat(
          "joint optimisation: soft map %d->%d is %dx%d, expected %dx%d", base, i,
          c.rows(), c.cols(), base_size, shapes[i].num_samples()));
    }
    bool any = false;
    for (int k = 0; k < c.outerSize(); ++k) {
      for (SoftMap::InnerIterator it(c, k); it; ++it) {
        if (!IsFinite(it.value()) || it.value() < 0.0) {
          return absl::InvalidArgumentError(absl::StrFormat(
              "joint optimisation: soft map %d->%d has a negative or non-finite entry",
              base, i));
        }
        any = any || it.value() > 0.0;
      }
    }
    if (!any) {
      return absl::FailedPreconditionError(absl::StrFormat(
          "joint optimisation: soft map %d->%d is empty (shape %d unreachable from the "
          "base in the model graph?)",
          base, i, i));
    }
  }

  // Candidates (eq 8) with fallbacks: rows of C for X_bi, columns for Y_ib.
  std::vector<JointCandidates> x_candidates(n), y_candidates(n);
  std::vector<sync_internal::JointCandidateCounts> x_counts(n), y_counts(n);
#pragma omp parallel for schedule(dynamic, 1) if (n * base_size >= 4096)
  for (int i = 0; i < n; ++i) {
    if (i == base) continue;
    x_candidates[i] = sync_internal::SelectJointCandidates(
        soft_maps[i], shapes[base].distances, options.delta, options.fallback_candidates,
        options.max_candidates, &x_counts[i]);
    const SoftMap transposed = soft_maps[i].transpose();
    y_candidates[i] = sync_internal::SelectJointCandidates(
        transposed, shapes[i].distances, options.delta, options.fallback_candidates,
        options.max_candidates, &y_counts[i]);
  }
  const sync_internal::JointProblemSetup setup =
      MakeSetup(initial, shapes, base, sigma, options);
  const sync_internal::JointProblem problem(setup, x_candidates, y_candidates);
  x_candidates.clear();
  y_candidates.clear();
  const double setup_seconds = SecondsSince(start);

  // Climb on the relaxation from C, round, then ICM.
  const auto climb_start = std::chrono::steady_clock::now();
  std::vector<double> x = problem.initial_values();
  sync_internal::ClimbResult climb = sync_internal::ClimbJoint(
      problem, options.max_iterations, options.relative_tolerance, &x);
  std::vector<double> one_hot = sync_internal::RoundJoint(problem, x);
  const double climbing_seconds = SecondsSince(climb_start);
  const JointObjectiveTerms rounded = problem.Evaluate(one_hot);
  const auto icm_start = std::chrono::steady_clock::now();
  const sync_internal::IcmResult icm =
      sync_internal::ImproveJointIcm(problem, options.max_icm_sweeps, &one_hot);
  const double icm_seconds = SecondsSince(icm_start);

  BaseMaps maps;
  maps.base = base;
  maps.x.resize(n);
  maps.y.resize(n);
  for (int r = 0; r < problem.num_rows(); ++r) {
    int label = kUnmapped;
    for (int a = problem.row_begin(r); a < problem.row_end(r); ++a) {
      if (one_hot[a] != 0.0) label = problem.label(a);
    }
    const int i = problem.row_shape(r);
    PointMap& out =
        problem.row_kind(r) == sync_internal::RowKind::kX ? maps.x[i] : maps.y[i];
    if (out.empty()) {
      out.assign(problem.row_kind(r) == sync_internal::RowKind::kX
                     ? base_size
                     : shapes[i].num_samples(),
                 kUnmapped);
    }
    out[problem.row_point(r)] = label;
  }

  if (summary != nullptr) {
    JointOptimizationSummary& s = *summary;
    s = JointOptimizationSummary();
    s.num_shapes = n;
    s.num_rows = problem.num_rows();
    s.num_candidates = problem.num_slots();
    for (int i = 0; i < n; ++i) {
      s.x_rows_soft_fallback += x_counts[i].soft_fallback;
      s.x_rows_neighbor_fallback += x_counts[i].neighbor_fallback;
      s.y_rows_soft_fallback += y_counts[i].soft_fallback;
      s.y_rows_neighbor_fallback += y_counts[i].neighbor_fallback;
      s.rows_capped += x_counts[i].capped + y_counts[i].capped;
    }
    s.iterations = climb.iterations;
    s.relaxed_initial = climb.trace.front();
    s.relaxed_final = climb.trace.back();
    s.objective_trace = std::move(climb.trace);
    s.rounded = rounded;
    s.final_terms = problem.Evaluate(one_hot);
    s.icm_sweeps = icm.sweeps;
    s.icm_changes = icm.changes;
    s.setup_seconds = setup_seconds;
    s.climbing_seconds = climbing_seconds;
    s.icm_seconds = icm_seconds;
  }
  return maps;
}

absl::StatusOr<JointObjectiveTerms> EvaluateJointObjective(
    const ModelGraph& initial, std::span<const Shape> shapes, const BaseMaps& maps,
    double sigma, const JointOptimizationOptions& options) {
  const int base = maps.base;
  CMAPS_RETURN_IF_ERROR(CheckCollection(initial, shapes, base, sigma, options));
  const int n = static_cast<int>(shapes.size());
  if (static_cast<int>(maps.x.size()) != n || static_cast<int>(maps.y.size()) != n) {
    return absl::InvalidArgumentError(
        absl::StrFormat("joint objective: %d X and %d Y maps for %d shapes",
                        maps.x.size(), maps.y.size(), n));
  }
  const int base_size = shapes[base].num_samples();
  std::vector<JointCandidates> x_candidates(n), y_candidates(n);
  for (int i = 0; i < n; ++i) {
    if (i == base) continue;
    const int size = shapes[i].num_samples();
    CMAPS_RETURN_IF_ERROR(CheckPointMap(maps.x[i], base_size, size, "X", i));
    CMAPS_RETURN_IF_ERROR(CheckPointMap(maps.y[i], size, base_size, "Y", i));
    x_candidates[i] = sync_internal::PointMapCandidates(maps.x[i]);
    y_candidates[i] = sync_internal::PointMapCandidates(maps.y[i]);
  }
  const sync_internal::JointProblemSetup setup =
      MakeSetup(initial, shapes, base, sigma, options);
  const sync_internal::JointProblem problem(setup, x_candidates, y_candidates);
  return problem.Evaluate(problem.initial_values());
}

}  // namespace cmaps
