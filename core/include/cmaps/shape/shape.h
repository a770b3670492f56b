// A preprocessed shape: the discrete metric space of the paper's Sec. 2.1 (M samples
// and their pairwise distances), plus what is needed to go back to mesh vertices.
#ifndef CMAPS_SHAPE_SHAPE_H_
#define CMAPS_SHAPE_SHAPE_H_

#include <Eigen/Core>
#include <span>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "cmaps/mesh/triangle_mesh.h"

namespace cmaps {

enum class Metric {
  kGeodesic,   // organic shapes: geodesic distances on the surface
  kEuclidean,  // man-made shapes: straight-line distances between samples
};

struct PreprocessOptions {
  int num_samples = 512;  // M in [2, 8192]; clamped to the main component's vertices
  Metric metric = Metric::kGeodesic;
  absl::Status Validate() const;
};

struct Shape {
  std::string name;
  TriangleMesh mesh;  // as loaded: vertex ids are the input file's ids
  Metric metric = Metric::kGeodesic;
  double area = 0.0;          // surface area in the file's units (of the main
                              // component: the whole surface when connected)
  double scale = 1.0;         // sqrt(area): every distance below is divided by it,
                              // so results do not depend on the shape's size
  std::vector<int> samples;   // M vertex ids, in farthest-point order
  Eigen::MatrixXf distances;  // M by M, symmetric, zero diagonal, units of scale
  double max_distance = 0.0;  // max entry of `distances`
  std::vector<int> vertex_to_sample;  // #V: nearest sample (geodesic Voronoi cell) of
                                      // every vertex; see docs/INPUT.md for vertices off
                                      // the main component and unreferenced vertices
                                      // (index into `samples`; vertices off the main
                                      // component take the sample of their nearest main
                                      // component vertex in space, so every entry is a
                                      // valid index)

  int num_samples() const { return static_cast<int>(samples.size()); }
};

// Samples `mesh` by farthest-point sampling and computes the distance matrix.
// Fails (InvalidArgument) when the mesh has fewer usable vertices than 2.
// The main component is component 0 of ConnectedComponents (mesh_validation.h), the
// largest by area; samples lie on it only. Geodesic distances are fast-marching ones
// (geodesic_distance.h), divided by sqrt(area): the samples and `distances` do not
// change when the mesh is moved, rotated or uniformly scaled. The M full solves run in
// parallel with OpenMP (omp_get_max_threads() threads). Also fails (InvalidArgument) on
// a non-finite coordinate, a face index out of range, or a main component of zero
// area.
absl::StatusOr<Shape> PreprocessShape(TriangleMesh mesh,
                                      const PreprocessOptions& options);

// num_samples() of every shape, in order: the sample counts ModelGraph::AddMap checks
// maps against.
std::vector<int> SampleCounts(std::span<const Shape> shapes);

// sigma of the paper (Sec. 3.2, eq 6): 0.05 times the mean over shapes of the
// maximum inter-sample distance, in the normalized units of Shape::distances.
double CollectionSigma(std::span<const Shape> shapes);

}  // namespace cmaps

#endif  // CMAPS_SHAPE_SHAPE_H_
