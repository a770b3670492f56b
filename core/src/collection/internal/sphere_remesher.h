// Isotropic remeshing of a surface given as a map G from the unit sphere, done on the
// sphere: the mesh lives in the parameter domain (vertices are unit vectors, faces a
// spherical triangulation) and edge lengths are measured on the surface, |G(p) - G(q)|.
// The classic loop of Botsch & Kobbelt 2004: split edges longer than 4/3 L, collapse
// edges shorter than 4/5 L, flip edges towards valence 6, relax vertices tangentially
// towards the centroid of their neighbours on the surface. Every vertex stays exactly
// on the surface (its position is G of its parameter point) and every move that
// would fold the parameter triangulation is refused, so the result is a valid
// triangulation of the surface whose vertices carry their parameter points: the
// ground truth of the default collection is read off them.
#ifndef CMAPS_COLLECTION_INTERNAL_SPHERE_REMESHER_H_
#define CMAPS_COLLECTION_INTERNAL_SPHERE_REMESHER_H_

#include <Eigen/Core>
#include <functional>

namespace cmaps::collection_internal {

using SurfaceMap = std::function<Eigen::Vector3d(const Eigen::Vector3d&)>;

struct SphereMesh {
  Eigen::MatrixX3d params;  // #V by 3 unit vectors
  Eigen::MatrixX3i faces;   // #F by 3, counter-clockwise seen from outside
};

struct RemeshOptions {
  double target_edge = 0.05;  // L, in surface units
  int iterations = 8;         // rounds of split / collapse / flip / relax
};

SphereMesh RemeshIsotropic(const SphereMesh& start, const SurfaceMap& surface,
                           const RemeshOptions& options);

}  // namespace cmaps::collection_internal

#endif  // CMAPS_COLLECTION_INTERNAL_SPHERE_REMESHER_H_
