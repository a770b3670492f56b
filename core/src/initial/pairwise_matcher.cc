// The orientation-aware functional-map matcher (see pairwise_matcher.h).
#include "cmaps/initial/pairwise_matcher.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <vector>

#include "absl/strings/str_cat.h"
#include "cmaps/base/status_macros.h"
#include "initial/internal/spectral_zoomout.h"

namespace cmaps {
namespace {

using internal::RowMatrixXf;

struct Candidate {
  Eigen::MatrixXd p;
  std::vector<int> vertex_images;
  PointMap map;
  double distortion = 0.0;
};

// The float basis rows of one pair, made once for all its candidates: both shapes'
// ZoomOut points (ZoomOut) and the source's samples and every target vertex (the
// read-off). They hold every function a P can use: ZoomOut's final size, or the
// initial basis when that is larger (then ZoomOut does nothing).
struct PairRows {
  int final_size = 0;
  RowMatrixXf source_points, target_points;
  RowMatrixXf source_samples, target_vertices;
  std::vector<int> sample_of_row;  // the source sample of each row of source_samples
  LandmarkPairs landmarks;         // local ids, for every start's initial map
  // The landmarks among the ZoomOut points: (row of source_points, row of
  // target_points), kept by every ZoomOut iteration.
  std::vector<std::pair<int, int>> fixed_points;
};

// Pairs of rows of `ss.points` and `ts.points` holding the landmarks' two vertices.
std::vector<std::pair<int, int>> LandmarkPoints(const LandmarkPairs& landmarks,
                                                const ShapeSpectrum& ss,
                                                const ShapeSpectrum& ts) {
  const auto rows_of = [](const ShapeSpectrum& s) {
    std::vector<int> row(s.laplacian.num_vertices(), -1);
    for (size_t r = 0; r < s.points.size(); ++r) row[s.points[r]] = static_cast<int>(r);
    return row;
  };
  const std::vector<int> source_row = rows_of(ss), target_row = rows_of(ts);
  std::vector<std::pair<int, int>> out;
  for (size_t i = 0; i < landmarks.source.size(); ++i) {
    const int a = source_row[landmarks.source[i]], b = target_row[landmarks.target[i]];
    if (a >= 0 && b >= 0) out.emplace_back(a, b);
  }
  return out;
}

// The rows of `guide` with an image, in local vertex ids (rows or images off either
// main component are left out).
LandmarkPairs GuideLandmarks(const PointMap& guide, const ShapeSpectrum& ss,
                             const ShapeSpectrum& ts) {
  LandmarkPairs out;
  const auto local = [](const ShapeSpectrum& s, int sample) {
    return sample >= 0 && sample < static_cast<int>(s.sample_local.size())
               ? s.sample_local[sample]
               : -1;
  };
  for (int i = 0; i < static_cast<int>(guide.size()); ++i) {
    const int a = local(ss, i), b = local(ts, guide[i]);
    if (a >= 0 && b >= 0) {
      out.source.push_back(a);
      out.target.push_back(b);
    }
  }
  return out;
}

PairRows MakePairRows(const Shape& source, const ShapeSpectrum& ss,
                      const ShapeSpectrum& ts, const MatcherOptions& options,
                      const PointMap& guide) {
  PairRows out;
  out.landmarks = GuideLandmarks(guide, ss, ts);
  out.fixed_points = LandmarkPoints(out.landmarks, ss, ts);
  const int available = std::min(ss.basis.size(), ts.basis.size());
  // The clamp of functional_map.h's ZoomOut.
  out.final_size = std::min(
      {options.zoomout.final_size, available, static_cast<int>(ss.points.size())});
  const int k = std::min(
      available, std::max(options.zoomout.final_size, options.functional_map.basis_size));
  out.source_points = internal::BasisRows(ss.basis.eigenvectors, ss.points, k);
  out.target_points = internal::BasisRows(ts.basis.eigenvectors, ts.points, k);
  std::vector<int> local;
  for (int i = 0; i < source.num_samples(); ++i) {
    const int c = i < static_cast<int>(ss.sample_local.size()) ? ss.sample_local[i] : -1;
    if (c >= 0) {
      local.push_back(c);
      out.sample_of_row.push_back(i);
    }
  }
  out.source_samples = internal::BasisRows(ss.basis.eigenvectors, local, k);
  out.target_vertices = ts.basis.eigenvectors.leftCols(k).cast<float>();
  return out;
}

// Reads P off at the source samples, among all target vertices (the adjoint form of
// PointMapFromFunctionalMap), then snaps the images to the target's samples and
// measures the distortion.
void ReadOffSamples(const Shape& source, const Shape& target, const ShapeSpectrum& ts,
                    const PairRows& rows, Candidate& out) {
  // The pruned search (exact: the brute force's images); for 512 queries it measured
  // about as fast as brute force (matcher_bench).
  const std::vector<int> images = internal::NearestMappedRows(
      rows.source_samples, rows.target_vertices, out.p, 1, true);
  out.map.assign(source.num_samples(), kUnmapped);
  out.vertex_images.assign(source.num_samples(), -1);
  const int target_vertices = static_cast<int>(target.vertex_to_sample.size());
  for (size_t r = 0; r < images.size(); ++r) {
    const int v = ts.laplacian.component_vertices[images[r]];
    const int sample = rows.sample_of_row[r];
    out.vertex_images[sample] = v;
    if (v < target_vertices) {
      const int t = target.vertex_to_sample[v];
      if (t >= 0 && t < target.num_samples()) out.map[sample] = t;
    }
  }
  out.distortion = SampleMapDistortion(source, target, out.map);
}

// ZoomOut of `p` up to `zoom_to` (functional_map.h) in single precision.
absl::StatusOr<Eigen::MatrixXd> Refine(const PairRows& rows, const Eigen::MatrixXd& p,
                                       int zoom_to, int step) {
  Eigen::MatrixXd out = internal::ZoomOutOnRows(rows.source_points, rows.target_points, p,
                                                std::min(zoom_to, rows.final_size), step,
                                                1, rows.fixed_points);
  if (!out.allFinite()) return absl::InternalError("ZoomOut produced non-finite values");
  return out;
}

// The initial map in a basis of `basis_size`, refined by ZoomOut up to `zoom_to`.
absl::StatusOr<Candidate> RunCandidate(const Shape& source, const ShapeSpectrum& ss,
                                       const Shape& target, const ShapeSpectrum& ts,
                                       const PairRows& rows,
                                       const MatcherOptions& options, bool reversed,
                                       int basis_size, int zoom_to) {
  FunctionalMapOptions fmap = options.functional_map;
  fmap.orientation_reversing = reversed;
  fmap.basis_size = basis_size;
  CMAPS_ASSIGN_OR_RETURN(const Eigen::MatrixXd initial,
                         FitFunctionalMap(ss, ts, fmap, rows.landmarks));
  Candidate out;
  CMAPS_ASSIGN_OR_RETURN(out.p, Refine(rows, initial, zoom_to, options.zoomout.step));
  ReadOffSamples(source, target, ts, rows, out);
  return out;
}

// Multi-start (see the header): every start refined to the selection size, the least
// distorted one refined on to the final size. ZoomOut from a P of size k continues
// exactly as the single run would, so one start gives the single-start map.
absl::StatusOr<Candidate> RunMultiStart(const Shape& source, const ShapeSpectrum& ss,
                                        const Shape& target, const ShapeSpectrum& ts,
                                        const PairRows& rows,
                                        const MatcherOptions& options) {
  const int basis_size = options.functional_map.basis_size;
  std::vector<int> sizes = {basis_size};
  for (const int size : options.extra_basis_sizes) {
    if (size < basis_size) sizes.push_back(size);
  }
  // One start: straight to the final size (no read-off at the selection size).
  const int selection = sizes.size() == 1
                            ? options.zoomout.final_size
                            : std::max(basis_size, std::min(options.selection_size,
                                                            options.zoomout.final_size));
  std::optional<Candidate> best;
  for (const int size : sizes) {
    CMAPS_ASSIGN_OR_RETURN(
        Candidate candidate,
        RunCandidate(source, ss, target, ts, rows, options, false, size, selection));
    if (!best || candidate.distortion < best->distortion) best = std::move(candidate);
    // A near-isometric first start needs no other: today's single-start map.
    if (best->distortion <= options.multi_start_min_distortion) break;
  }
  if (selection < options.zoomout.final_size) {
    CMAPS_ASSIGN_OR_RETURN(
        best->p, Refine(rows, best->p, options.zoomout.final_size, options.zoomout.step));
    ReadOffSamples(source, target, ts, rows, *best);
  }
  return *std::move(best);
}

}  // namespace

absl::Status MatcherOptions::Validate() const {
  CMAPS_RETURN_IF_ERROR(functional_map.Validate());
  CMAPS_RETURN_IF_ERROR(zoomout.Validate());
  if (!(weight_scale > 0.0 && std::isfinite(weight_scale))) {
    return absl::InvalidArgumentError("weight_scale must be finite and > 0");
  }
  if (!(min_weight > 0.0 && min_weight <= 1.0)) {
    return absl::InvalidArgumentError("min_weight must be in (0, 1]");
  }
  if (selection_size < 2) {
    return absl::InvalidArgumentError("selection_size must be >= 2");
  }
  if (!(multi_start_min_distortion >= 0.0)) {
    return absl::InvalidArgumentError("multi_start_min_distortion must be >= 0");
  }
  for (const int size : extra_basis_sizes) {
    if (size < 2 || size > 200) {
      return absl::InvalidArgumentError("extra_basis_sizes must be in [2, 200]");
    }
  }
  return absl::OkStatus();
}

double SampleMapDistortion(const Shape& source, const Shape& target,
                           const PointMap& map) {
  const int m = std::min<int>(source.num_samples(), static_cast<int>(map.size()));
  if (source.distances.rows() < m || target.distances.rows() < target.num_samples()) {
    return 0.0;
  }
  double total = 0.0;
  int64_t count = 0;
  for (int i = 0; i < m; ++i) {
    const int ti = map[i];
    if (ti < 0 || ti >= target.distances.rows()) continue;
    for (int j = i + 1; j < m; ++j) {
      const int tj = map[j];
      if (tj < 0 || tj >= target.distances.rows()) continue;
      total += std::abs(static_cast<double>(source.distances(i, j)) -
                        static_cast<double>(target.distances(ti, tj)));
      ++count;
    }
  }
  return count > 0 ? total / static_cast<double>(count) : 0.0;
}

absl::StatusOr<PairwiseMatch> MatchShapes(const Shape& source,
                                          const ShapeSpectrum& source_spectrum,
                                          const Shape& target,
                                          const ShapeSpectrum& target_spectrum,
                                          const MatcherOptions& options,
                                          const PointMap& guide) {
  CMAPS_RETURN_IF_ERROR(options.Validate());
  if (static_cast<int>(target.vertex_to_sample.size()) != target.mesh.num_vertices() ||
      target_spectrum.laplacian.vertex_to_component.size() !=
          static_cast<size_t>(target.mesh.num_vertices()) ||
      source_spectrum.laplacian.vertex_to_component.size() !=
          static_cast<size_t>(source.mesh.num_vertices())) {
    return absl::InvalidArgumentError(
        absl::StrCat("spectra do not belong to shapes ", source.name, ", ", target.name));
  }
  if (!guide.empty() && static_cast<int>(guide.size()) != source.num_samples()) {
    return absl::InvalidArgumentError(
        absl::StrCat("guide map of ", source.name, " -> ", target.name, " has ",
                     guide.size(), " rows for ", source.num_samples(), " samples"));
  }
  const PairRows rows =
      MakePairRows(source, source_spectrum, target_spectrum, options, guide);
  CMAPS_ASSIGN_OR_RETURN(Candidate best, RunMultiStart(source, source_spectrum, target,
                                                       target_spectrum, rows, options));
  bool reversed = false;
  if (options.try_reversed_orientation) {
    CMAPS_ASSIGN_OR_RETURN(
        Candidate other,
        RunCandidate(source, source_spectrum, target, target_spectrum, rows, options,
                     true, options.functional_map.basis_size,
                     options.zoomout.final_size));
    // Only a clearly better reversed map wins: for a symmetric body both candidates
    // are isometric and the orientation-preserving one must be kept.
    if (other.distortion < 0.7 * best.distortion) {
      best = std::move(other);
      reversed = true;
    }
  }
  PairwiseMatch out;
  out.map = std::move(best.map);
  out.vertex_images = std::move(best.vertex_images);
  out.functional_map = std::move(best.p);
  out.distortion = best.distortion;
  out.reversed = reversed;
  out.weight = std::clamp(std::exp(-out.distortion / options.weight_scale),
                          options.min_weight, 1.0);
  return out;
}

}  // namespace cmaps
