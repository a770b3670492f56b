// Geodesic distances on a triangle mesh by fast marching (Kimmel & Sethian 1998), the
// metric of the organic shapes of the paper's Sec. 2.1.
//
// Why fast marching and not the edge graph: Dijkstra on the edges over-estimates
// geodesic distances by several percent (a path along edges zig-zags). Fast marching
// updates a vertex from a whole triangle whose two other vertices are known, so the
// front may cross faces. Two local updates are offered (see TriangleUpdate). Measured
// at ~5k vertices (tests/shape/geodesic_distance_test.cc prints the figures), mean /
// max relative error over all vertices, 3 sources each:
//   surface                      point source    planar front    edge Dijkstra
//   unit sphere (great circle)   0.20% / 0.9%    1.2% / 25%      5.8% / 42%
//   irregular plane (Euclidean)  0.007% / 1.7%   0.95% / 15%     6.1% / 74%
//   cylinder (unrolled)          0.010% / 0.17%  1.0% / 12%      6.0% / 48%
// so the point-source update is the default. Its one weakness is a front that bends
// around a vertex (a boundary corner or a saddle): there the true front is a circle
// with an offset, which it approximates to about 1% behind the vertex. One solve on a
// 5k-vertex mesh takes about 1 ms.
//
// Obtuse triangles break the causality the marching relies on (the vertex at the
// obtuse angle can be reached before both others are known). As Kimmel & Sethian
// do, each obtuse angle is split: faces are unfolded into the plane across the
// opposite edge until a mesh vertex V appears in the section of directions that makes
// both halves non-obtuse, and the vertex is updated from the two virtual triangles
// (T, P, V) and (T, V, Q) instead of the face. When no such V exists within a few
// unfoldings (a boundary or a non-manifold edge is met), the obtuse face itself is
// kept; the summary counts both cases.
//
// With several sources, a triangle update only combines two vertices reached from the
// same source (between two sources the point-source model would invent a bogus one).
//
// Triangle soups are fine: non-manifold edges stop the unfolding only, degenerate
// (zero-area) faces contribute their edges but no triangle update (no NaN), several
// components and unreferenced vertices get +infinity when no source reaches them.
#ifndef CMAPS_SHAPE_GEODESIC_DISTANCE_H_
#define CMAPS_SHAPE_GEODESIC_DISTANCE_H_

#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "cmaps/mesh/triangle_mesh.h"

namespace cmaps {

enum class TriangleUpdate {
  // The value at T is the distance from a virtual point source S placed (in the
  // unfolded plane of the triangle) at the known distances from P and Q; valid when
  // the segment S-T crosses the edge P-Q. Exact for a point source on a flat mesh.
  kPointSource,
  // Kimmel & Sethian 1998: the front is linear inside the triangle (|grad u| = 1),
  // with their upwind condition. First-order; kept for comparison.
  kPlanarFront,
};

struct GeodesicOptions {
  TriangleUpdate update = TriangleUpdate::kPointSource;
  bool split_obtuse = true;  // split obtuse angles by unfolding (see above)
  int max_unfoldings = 10;   // faces unfolded per obtuse angle before giving up
  absl::Status Validate() const;
};

struct GeodesicSummary {
  int64_t num_vertices = 0;
  int64_t num_faces = 0;
  int64_t num_edges = 0;             // undirected, deduplicated
  int64_t num_degenerate_faces = 0;  // repeated vertex or (near) zero area: edges only
  int64_t num_obtuse_angles = 0;
  int64_t num_obtuse_split = 0;      // obtuse angles split through a virtual vertex
  int64_t num_triangle_updates = 0;  // directed stencils (vertex, other, target)
  std::string BriefReport() const;
};

// Build once (adjacency, per-face geometry, obtuse splits), then query from any number
// of threads: every query method is const and touches only its Workspace.
class GeodesicDistance {
 public:
  // Scratch memory of one query (heap, vertex states). Reuse one per thread to avoid
  // allocations; never share one between threads at the same time.
  class Workspace {
   public:
    Workspace() = default;

   private:
    friend class GeodesicDistance;
    std::vector<std::pair<double, int>> heap;  // (distance, vertex), 4-ary
    std::vector<int> heap_position;            // -1 when not in the heap
    std::vector<uint8_t> accepted;             // per-vertex march state
    std::vector<int> owner;         // several sources: the source that reached a vertex
    std::vector<double> tentative;  // used by RelaxNearest only; kept at +inf
    std::vector<int> touched;
    bool relax_ready = false;  // tentative == +inf and accepted == 0 everywhere
  };

  // Fails (InvalidArgument) on a face id outside [0, #V) or a non-finite coordinate.
  static absl::StatusOr<GeodesicDistance> Create(const TriangleMesh& mesh,
                                                 const GeodesicOptions& options = {});

  int num_vertices() const { return num_vertices_; }
  const GeodesicSummary& summary() const { return summary_; }

  // #V distances (mesh units) to the nearest of `sources`; +infinity where no source
  // reaches. Source ids outside [0, #V) are ignored.
  Eigen::VectorXd DistancesFrom(std::span<const int> sources) const;
  // The same into a caller's buffer (resized to #V only when its size differs).
  // `workspace` may be null (a temporary one is used).
  void DistancesFrom(std::span<const int> sources, Eigen::VectorXd* distances,
                     Workspace* workspace = nullptr) const;

  // The inner step of farthest-point sampling: marches from `source` and, wherever its
  // distance d is smaller than nearest_distance[v], sets nearest_distance[v] = d and
  // nearest_label[v] = label. The front is not propagated past vertices where it does
  // not improve, so the cost is that of the improved region (about #V / k for the k-th
  // sample) instead of #V. For an exact metric the result equals the full solve (a
  // vertex behind a non-improved one cannot improve, by the triangle inequality); for
  // the discrete one it differs at most by the (tiny) triangle-inequality defect of the
  // fast-marching distances near cell borders. Sizes: both arrays #V. Returns the number
  // of vertices improved; an out-of-range source improves nothing.
  int RelaxNearest(int source, int label, Eigen::VectorXd* nearest_distance,
                   std::vector<int>* nearest_label, Workspace* workspace = nullptr) const;

 private:
  // One directed triangle update, stored with the vertex whose acceptance triggers it.
  // Frame: this vertex at (0, 0), `other` at (c, 0), `target` at (tx, ty), ty > 0.
  struct Stencil {
    int target;
    int other;
    double c;
    double tx;
    double ty;
  };
  struct Neighbor {
    int vertex;
    double length;
  };

  enum class MarchMode { kSingleSource, kMultiSource, kRelax };

  GeodesicDistance() = default;
  template <TriangleUpdate kUpdate, MarchMode kMode>
  int March(std::span<const int> sources, double* distances, int label,
            double* nearest_distance, int* nearest_label, Workspace& ws) const;

  int num_vertices_ = 0;
  TriangleUpdate update_ = TriangleUpdate::kPointSource;
  std::vector<int> edge_offsets_;     // #V + 1
  std::vector<Neighbor> edges_;       // both directions
  std::vector<int> stencil_offsets_;  // #V + 1
  std::vector<Stencil> stencils_;
  GeodesicSummary summary_;
};

// One-off convenience: builds a GeodesicDistance and queries it once.
absl::StatusOr<Eigen::VectorXd> GeodesicDistancesFrom(
    const TriangleMesh& mesh, std::span<const int> sources,
    const GeodesicOptions& options = {});

}  // namespace cmaps

#endif  // CMAPS_SHAPE_GEODESIC_DISTANCE_H_
