// Whether a sample map keeps the surface's orientation or mirrors it.
//
// A left-right flip of a body with an intrinsic bilateral symmetry is as isometric as
// the right map (pairwise_matcher.h: the weight cannot see it), but it reverses the
// orientation of the surface, which the right map keeps. The test is discrete and
// local: for a sample a and two of its nearest samples b, c, the sign of
// ((x_b - x_a) x (x_c - x_a)) . n_a says on which side of the tangent plane's rotation
// the triple turns; a map that keeps orientation keeps the sign at the images. The
// normals n are those of the consistently oriented, outward faces of laplacian.h, so
// a mirrored copy of a shape is told apart from the shape, and a rigid motion changes
// nothing.
//
// The score is the mean of the sign products over the triples whose three images are
// distinct and near each other, weighted by the sines of both triangles' angles at a
// (near-collinear triples carry no orientation): +1 for an orientation-preserving map,
// -1 for a mirror, near 0 for a map of random images.
//
// Used by bench/initial_maps_bench to tell what kind of flips the matcher makes
// (docs/RESULTS.md, "What the matcher's flips are"): its flipped maps keep orientation
// (limbs swapped left-right with their front and back, not mirrored), which is why the
// orientation term of functional_map.h does not remove them, and why this score
// cannot either.
#ifndef CMAPS_INITIAL_MAP_ORIENTATION_H_
#define CMAPS_INITIAL_MAP_ORIENTATION_H_

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "cmaps/initial/laplacian.h"
#include "cmaps/maps/point_map.h"
#include "cmaps/shape/shape.h"

namespace cmaps {

// Per sample: position, outward unit normal and nearest samples, once per shape.
struct SampleFrames {
  static constexpr int kNeighbors = 6;
  Eigen::MatrixX3d positions;  // M by 3, units of sqrt(area)
  Eigen::MatrixX3d normals;    // M by 3; zero rows off the main component
  std::vector<std::array<int, kNeighbors>> neighbors;  // by Shape::distances; -1
                                                       // where there are fewer
  double neighbor_radius = 0.0;  // median straight-line distance to the last one

  int num_samples() const { return static_cast<int>(neighbors.size()); }
};

// `laplacian` is BuildCotanLaplacian(shape.mesh) (its oriented faces give the normals).
SampleFrames ComputeSampleFrames(const Shape& shape, const CotanLaplacian& laplacian);

struct OrientationScore {
  double score = 0.0;   // in [-1, 1], see above; 0 without triples
  int64_t triples = 0;  // triples that counted
};

// `map` has source.num_samples() entries, images in the target's samples. A triple
// counts when its images are distinct and within `reach` target neighbour radii (in
// space) of the image of a, so that the image triangle is local too.
OrientationScore MapOrientation(const SampleFrames& source, const SampleFrames& target,
                                const PointMap& map, double reach = 3.0);

}  // namespace cmaps

#endif  // CMAPS_INITIAL_MAP_ORIENTATION_H_
