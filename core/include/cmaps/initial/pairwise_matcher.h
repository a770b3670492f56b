// The built-in pairwise matcher: an initial map X_ij^init between the samples of two
// shapes (the paper's Sec. 2.2 takes these as given; cmaps computes them when the user
// has only meshes). Orientation-aware functional map (functional_map.h: descriptors,
// Laplacian and descriptor commutativity, and the orientation term of Ren et al. 2018,
// which rejects left-right flips), refined by ZoomOut on the ZoomOut points, then read
// off at the source samples by nearest neighbours among all target vertices and
// snapped to the target's samples (its geodesic Voronoi cells).
//
// Weight (w_ij^init > 0): how isometric the sample map is, in the spirit of Kim et al.
// 2012's map confidence: w = exp(-distortion / weight_scale), distortion the mean over
// all pairs of mapped samples (s, s') of |d_S(s, s') - d_T(T(s), T(s'))| in units of
// sqrt(area). A flipped map of a symmetric body is as isometric as the right one, so
// the weight cannot see flips; the orientation term and the collection's cycle
// consistency do.
#ifndef CMAPS_INITIAL_PAIRWISE_MATCHER_H_
#define CMAPS_INITIAL_PAIRWISE_MATCHER_H_

#include <Eigen/Core>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "cmaps/initial/functional_map.h"
#include "cmaps/initial/shape_spectrum.h"
#include "cmaps/maps/point_map.h"
#include "cmaps/shape/shape.h"

namespace cmaps {

struct MatcherOptions {
  FunctionalMapOptions functional_map;
  ZoomOutOptions zoomout;
  // Also fit with the orientation term reversed and keep it when its refined map is
  // clearly more isometric (a safety net for meshes whose normals could not be
  // oriented, e.g. non-orientable soups). Costs a second ZoomOut.
  bool try_reversed_orientation = false;
  // Multi-start: also fit the initial functional map in these smaller bases (each
  // refined by the same ZoomOut) and keep the candidate whose sample map is the least
  // distorted (SampleMapDistortion; Kim et al. 2011 choose among candidate maps the
  // same way). A small basis holds only the coarse functions that still correspond
  // across different bodies, where the full basis may lock onto a wrong match of
  // finer ones; on near-isometric pairs the candidates agree. The candidates are
  // compared after ZoomOut to selection_size (multi-resolution: the coarse map decides,
  // cheaply), and only the winner is refined on to zoomout.final_size. Entries must be
  // in [2, 200]; sizes >= functional_map.basis_size are skipped.
  std::vector<int> extra_basis_sizes;
  int selection_size = 40;
  // The other starts run only when the first one's distortion at selection_size is
  // above this (units of sqrt(area)): near-isometric pairs keep the single-start map
  // at the single-start cost.
  double multi_start_min_distortion = 0.0;
  double weight_scale = 0.05;  // distortion giving weight 1/e
  double min_weight = 1e-3;    // weights are clamped to [min_weight, 1]
  absl::Status Validate() const;
};

struct PairwiseMatch {
  PointMap map;                    // M_S target sample indices (kUnmapped possible)
  std::vector<int> vertex_images;  // M_S target mesh vertex ids before snapping (-1)
  Eigen::MatrixXd functional_map;  // final P, k_S by k_T (functional_map.h)
  double distortion = 0.0;         // see above, units of sqrt(area)
  double weight = 1.0;
  bool reversed = false;  // the reversed-orientation candidate won
};

// `source` / `target` with their spectra (computed from the same shapes). `guide`:
// empty, or a sample map of the pair (e.g. the user's keypoint matches, cleaned) whose
// mapped rows become landmarks: of every initial functional map (functional_map.h),
// and of ZoomOut, whose every iteration keeps their images where they are on the
// ZoomOut points. Fails on bad options, inconsistent spectra or a guide of the wrong
// size.
absl::StatusOr<PairwiseMatch> MatchShapes(const Shape& source,
                                          const ShapeSpectrum& source_spectrum,
                                          const Shape& target,
                                          const ShapeSpectrum& target_spectrum,
                                          const MatcherOptions& options = {},
                                          const PointMap& guide = {});

// The distortion above for any sample map (kUnmapped entries skipped).
double SampleMapDistortion(const Shape& source, const Shape& target, const PointMap& map);

}  // namespace cmaps

#endif  // CMAPS_INITIAL_PAIRWISE_MATCHER_H_
