// The default collection: a deterministic, self-made benchmark of articulated figures
// with ground truth, generated in a few seconds and needing no external data. It is
// what the CLI, the examples and the tests use when no real collection is at hand.
//
// Every shape is one figure (a humanoid with head, arms and legs, or a four-legged
// animal with a head and a tail) defined as a parametric surface over the unit
// sphere, then posed: limbs bend smoothly at two joints, the body bends and twists
// mildly, all nearly isometric, so intrinsic methods apply. Each shape is meshed on
// its own by isotropic remeshing from a differently rotated icosphere, with its own
// vertex count and (by default) a shuffled vertex order, so no two shapes share
// connectivity and the identity map means nothing. Ground truth goes through
// template points on the parameter sphere, exactly like FAUST / TOSCA's .vts files:
// template point k is vertex template_to_vertex[k] of every shape; the mirrored ground
// truth uses the parameter-space reflection x -> -x, a left-right symmetry of the rest
// shape (every fourth shape also gets a mirror-symmetric pose).
#ifndef CMAPS_COLLECTION_DEFAULT_COLLECTION_H_
#define CMAPS_COLLECTION_DEFAULT_COLLECTION_H_

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "cmaps/eval/ground_truth.h"
#include "cmaps/mesh/triangle_mesh.h"

namespace cmaps {

enum class FigureKind {
  kHumanoid,   // upright body, head, two arms, two legs (about 2.4 units tall)
  kQuadruped,  // horizontal body, head, tail, four legs (about 2.2 units long)
};

struct DefaultCollectionOptions {
  int num_shapes = 12;             // 8..1000 shapes
  uint64_t seed = 2012;            // same options, same collection (per platform libm)
  int num_template_points = 1000;  // ground-truth template points K, 1..100000
  FigureKind figure = FigureKind::kHumanoid;
  int min_vertices = 1500;        // each shape's target vertex count is drawn in
  int max_vertices = 5000;        //   [min, max] (200..50000); the remesher lands
                                  //   within a few percent of it
  double pose_amplitude = 1.0;    // scales every joint angle, 0..1.5 (0: rest pose)
  bool random_similarity = true;  // random rotation, translation in [-1, 1]^3 and
                                  //   scale in [0.8, 1.25] per shape, so extrinsic
                                  //   cues (upright, facing +z) cannot be exploited
  bool shuffle_vertices = true;   // random vertex order per shape
  absl::Status Validate() const;
};

struct GeneratedCollection {
  std::vector<TriangleMesh> meshes;  // names "figure_00", "figure_01", ...
  // Per shape, K entries; template_to_vertex_mirrored always set.
  std::vector<ShapeGroundTruth> ground_truth;
  // Per shape, K by 3: where each template point lies on the posed surface, in the
  // mesh's units. The ground-truth vertex is the mesh vertex nearest to it (within an
  // edge or so).
  std::vector<Eigen::MatrixX3d> template_positions;
  // K entries: template_mirror[k] is the template point at the mirror image of point
  // k (an involution; fixed points lie on the symmetry plane). Hence
  // ground_truth[s].template_to_vertex_mirrored[k] ==
  // ground_truth[s].template_to_vertex[template_mirror[k]].
  std::vector<int> template_mirror;
  std::vector<bool> symmetric_pose;  // per shape: pose mirror-symmetric (every 4th)
};

// The name of figure `index` of `num_shapes`: "figure_07", zero-padded to at least two
// digits and to as many as the largest index has ("figure_007" of 1000), so that the
// names sort in generation order (the order every tool reads a folder in).
std::string FigureName(int index, int num_shapes);

// Generates the collection. Fails (InvalidArgument) on invalid options only.
absl::StatusOr<GeneratedCollection> GenerateDefaultCollection(
    const DefaultCollectionOptions& options = {});

// Writes <dir>/<name>.off and <dir>/corres/<name>.vts and .sym.vts (1-based, one id
// per line: the faust5k convention), so ReadTemplateGroundTruth and the mesh readers
// serve it like a benchmark folder. Creates the folders; each file is written
// through a temporary file and a rename.
absl::Status WriteCollection(const GeneratedCollection& collection,
                             const std::filesystem::path& dir);

}  // namespace cmaps

#endif  // CMAPS_COLLECTION_DEFAULT_COLLECTION_H_
