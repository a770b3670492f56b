// Extremities of a shape and their correspondences between two shapes: landmarks that
// hold across different bodies of one kind (issue 16), where spectral descriptors
// do not.
//
// Extremities (Kim et al. 2011, the sample points of Blended Intrinsic Maps): the
// samples at which the average geodesic distance AGD(s) = mean_t d(s, t) is a local
// maximum within a geodesic radius: the tips of limbs, fingers, ears and tails. Their
// number and order change little between bodies of one kind, where the fine
// eigenfunctions that functional maps rely on do not correspond.
//
// Matching (spectral graph matching, Leordeanu & Hebert 2005, grown greedily): a
// candidate is an extremity pair (a, b); two candidates agree when they keep the
// geodesic distance between their points up to a relative tolerance,
//   W((a,b), (a',b')) = exp(-(d_S(a,a') - d_T(b,b'))^2 / (tau (d_S + d_T) / 2)^2),
// distances in units of each shape's mean AGD (so that a thicker or longer body of the
// same kind keeps its proportions). From every candidate as a seed, the candidate that
// agrees most with those chosen is added while its mean agreement stays above
// min_agreement; the set of largest total agreement wins. The choice is intrinsic, so a
// left-right symmetric body has two equally good answers (see MatchExtremities).
#ifndef CMAPS_INITIAL_EXTREMITIES_H_
#define CMAPS_INITIAL_EXTREMITIES_H_

#include <vector>

#include "absl/status/status.h"
#include "cmaps/maps/point_map.h"
#include "cmaps/shape/shape.h"

namespace cmaps {

struct ExtremityOptions {
  // A sample is an extremity when no sample within this geodesic radius (units of
  // sqrt(area)) has a larger AGD, and its AGD is above the shape's median.
  double radius = 0.15;
  int max_extremities = 16;    // the largest AGDs are kept
  double tolerance = 0.25;     // tau: relative distance change of agreeing pairs
  double min_agreement = 0.5;  // mean W of a candidate with the chosen set
  int min_landmarks = 3;       // fewer matched pairs give no landmarks at all
  absl::Status Validate() const;
};

// Sample indices of the extremities of `shape` (its distance matrix), largest AGD
// first. Empty when the shape has fewer than 2 samples.
std::vector<int> FindExtremities(const Shape& shape,
                                 const ExtremityOptions& options = {});

struct ExtremityMatch {
  PointMap map;            // source.num_samples() entries, kUnmapped but at the matches
  int num_matches = 0;     // mapped rows (0, or at least options.min_landmarks)
  double agreement = 0.0;  // total W over the chosen pairs of candidates
};

// The best extremity correspondence between two shapes (see above), and with
// `alternatives` > 1 up to that many distinct answers, best first: the second is
// usually the mirror of the first on a symmetric body. `source_extremities` and
// `target_extremities` are FindExtremities of the two shapes.
std::vector<ExtremityMatch> MatchExtremities(const Shape& source,
                                             const std::vector<int>& source_extremities,
                                             const Shape& target,
                                             const std::vector<int>& target_extremities,
                                             const ExtremityOptions& options = {},
                                             int alternatives = 1);

}  // namespace cmaps

#endif  // CMAPS_INITIAL_EXTREMITIES_H_
