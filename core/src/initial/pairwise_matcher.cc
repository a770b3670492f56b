// The orientation-aware functional-map matcher (see pairwise_matcher.h).
#include "cmaps/initial/pairwise_matcher.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <vector>

#include "absl/strings/str_cat.h"
#include "cmaps/base/status_macros.h"

namespace cmaps {
namespace {

struct Candidate {
  Eigen::MatrixXd p;
  std::vector<int> vertex_images;
  PointMap map;
  double distortion = 0.0;
};

// Reads P off at the source samples, among all target vertices, then snaps the images
// to the target's samples and measures the distortion.
void ReadOffSamples(const Shape& source, const ShapeSpectrum& ss, const Shape& target,
                    const ShapeSpectrum& ts, Candidate& out) {
  std::vector<int> queries, rows;
  for (int i = 0; i < source.num_samples(); ++i) {
    const int c = i < static_cast<int>(ss.sample_local.size()) ? ss.sample_local[i] : -1;
    if (c >= 0) {
      queries.push_back(c);
      rows.push_back(i);
    }
  }
  std::vector<int> all_target(ts.laplacian.num_vertices());
  for (int c = 0; c < ts.laplacian.num_vertices(); ++c) all_target[c] = c;
  const std::vector<int> images =
      PointMapFromFunctionalMap(ss, ts, out.p, queries, all_target);
  out.map.assign(source.num_samples(), kUnmapped);
  out.vertex_images.assign(source.num_samples(), -1);
  const int target_vertices = static_cast<int>(target.vertex_to_sample.size());
  for (size_t r = 0; r < rows.size(); ++r) {
    const int v = ts.laplacian.component_vertices[images[r]];
    out.vertex_images[rows[r]] = v;
    if (v < target_vertices) {
      const int t = target.vertex_to_sample[v];
      if (t >= 0 && t < target.num_samples()) out.map[rows[r]] = t;
    }
  }
  out.distortion = SampleMapDistortion(source, target, out.map);
}

// The initial map in a basis of `basis_size`, refined by ZoomOut up to `zoom_to`.
absl::StatusOr<Candidate> RunCandidate(const Shape& source, const ShapeSpectrum& ss,
                                       const Shape& target, const ShapeSpectrum& ts,
                                       const MatcherOptions& options, bool reversed,
                                       int basis_size, int zoom_to) {
  FunctionalMapOptions fmap = options.functional_map;
  fmap.orientation_reversing = reversed;
  fmap.basis_size = basis_size;
  CMAPS_ASSIGN_OR_RETURN(const Eigen::MatrixXd initial, FitFunctionalMap(ss, ts, fmap));
  ZoomOutOptions zoomout = options.zoomout;
  zoomout.final_size = zoom_to;
  Candidate out;
  CMAPS_ASSIGN_OR_RETURN(out.p, ZoomOut(ss, ts, initial, zoomout));
  ReadOffSamples(source, ss, target, ts, out);
  return out;
}

// Multi-start (see the header): every start refined to the selection size, the least
// distorted one refined on to the final size. ZoomOut from a P of size k continues
// exactly as the single run would, so one start gives the single-start map.
absl::StatusOr<Candidate> RunMultiStart(const Shape& source, const ShapeSpectrum& ss,
                                        const Shape& target, const ShapeSpectrum& ts,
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
        RunCandidate(source, ss, target, ts, options, false, size, selection));
    if (!best || candidate.distortion < best->distortion) best = std::move(candidate);
    // A near-isometric first start needs no other: today's single-start map.
    if (best->distortion <= options.multi_start_min_distortion) break;
  }
  if (selection < options.zoomout.final_size) {
    CMAPS_ASSIGN_OR_RETURN(best->p, ZoomOut(ss, ts, best->p, options.zoomout));
    ReadOffSamples(source, ss, target, ts, *best);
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
                                          const MatcherOptions& options) {
  CMAPS_RETURN_IF_ERROR(options.Validate());
  if (static_cast<int>(target.vertex_to_sample.size()) != target.mesh.num_vertices() ||
      target_spectrum.laplacian.vertex_to_component.size() !=
          static_cast<size_t>(target.mesh.num_vertices()) ||
      source_spectrum.laplacian.vertex_to_component.size() !=
          static_cast<size_t>(source.mesh.num_vertices())) {
    return absl::InvalidArgumentError(
        absl::StrCat("spectra do not belong to shapes ", source.name, ", ", target.name));
  }
  CMAPS_ASSIGN_OR_RETURN(Candidate best, RunMultiStart(source, source_spectrum, target,
                                                       target_spectrum, options));
  bool reversed = false;
  if (options.try_reversed_orientation) {
    CMAPS_ASSIGN_OR_RETURN(
        Candidate other,
        RunCandidate(source, source_spectrum, target, target_spectrum, options, true,
                     options.functional_map.basis_size, options.zoomout.final_size));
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
