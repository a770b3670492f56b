// Preprocessing of one shape (Sec. 2.1): main component, farthest-point samples, the
// M x M distance matrix in units of sqrt(area), and the vertex -> sample map.
//
// Parallelism: farthest-point sampling is sequential by nature (each sample depends on
// all earlier fields), but it only needs each new field where it improves the nearest
// distance, which RelaxNearest marches at a small fraction of a full solve. So the
// samples are chosen first, sequentially and cheaply; then the M full single-source
// solves that give the matrix rows run in parallel (OpenMP, dynamic schedule), and
// the geodesic Voronoi cells are taken as the minimum over these full fields (the
// same fields the matrix comes from), reduced per thread and merged in a fixed order
// so the result does not depend on the number of threads.
#include "cmaps/shape/shape.h"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "absl/strings/str_format.h"
#include "cmaps/base/status_macros.h"
#include "cmaps/mesh/mesh_validation.h"
#include "cmaps/shape/farthest_point_sampling.h"
#include "cmaps/shape/geodesic_distance.h"
#include "shape/internal/nearest_point.h"

namespace cmaps {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

// Lexicographic (distance, sample index) minimum, so ties go to the earlier sample
// whatever the order of evaluation; best_i < 0 means "none yet".
inline bool Closer(double d, int i, double best_d, int best_i) {
  return best_i < 0 || d < best_d || (d == best_d && i < best_i);
}

struct GeodesicResult {
  Eigen::MatrixXf distances;          // M x M, column i = field of sample i
  std::vector<int> vertex_to_sample;  // #V, -1 off the main component
};

GeodesicResult GeodesicMatrix(const GeodesicDistance& geodesic,
                              const std::vector<int>& samples, double scale) {
  const int m = static_cast<int>(samples.size());
  const int nv = geodesic.num_vertices();
  GeodesicResult result;
  result.distances.resize(m, m);
  std::vector<double> best_d(nv, kInfinity);
  result.vertex_to_sample.assign(nv, -1);
  const int threads = std::max(1, std::min(omp_get_max_threads(), m));
#pragma omp parallel num_threads(threads)
  {
    GeodesicDistance::Workspace ws;
    Eigen::VectorXd field;
    std::vector<double> my_d(nv, kInfinity);
    std::vector<int> my_i(nv, -1);
#pragma omp for schedule(dynamic, 4)
    for (int i = 0; i < m; ++i) {
      const int src[1] = {samples[i]};
      geodesic.DistancesFrom(src, &field, &ws);
      for (int j = 0; j < m; ++j) {
        result.distances(j, i) = static_cast<float>(field[samples[j]] / scale);
      }
      for (int v = 0; v < nv; ++v) {
        if (field[v] < kInfinity && Closer(field[v], i, my_d[v], my_i[v])) {
          my_d[v] = field[v];
          my_i[v] = i;
        }
      }
    }
#pragma omp critical(cmaps_shape_voronoi_merge)
    for (int v = 0; v < nv; ++v) {
      if (my_i[v] >= 0 &&
          Closer(my_d[v], my_i[v], best_d[v], result.vertex_to_sample[v])) {
        best_d[v] = my_d[v];
        result.vertex_to_sample[v] = my_i[v];
      }
    }
  }
  return result;
}

Eigen::MatrixXf EuclideanMatrix(const Eigen::MatrixX3d& vertices,
                                const std::vector<int>& samples, double scale) {
  const int m = static_cast<int>(samples.size());
  Eigen::MatrixXf distances(m, m);
  for (int i = 0; i < m; ++i) {
    for (int j = 0; j < m; ++j) {
      distances(j, i) = static_cast<float>(
          (vertices.row(samples[i]) - vertices.row(samples[j])).norm() / scale);
    }
  }
  return distances;
}

absl::Status CheckMesh(const TriangleMesh& mesh) {
  if (!mesh.vertices.allFinite()) {
    return absl::InvalidArgumentError(
        absl::StrFormat("%s: a vertex has a non-finite coordinate", mesh.name));
  }
  for (int f = 0; f < mesh.num_faces(); ++f) {
    for (int k = 0; k < 3; ++k) {
      const int v = mesh.faces(f, k);
      if (v < 0 || v >= mesh.num_vertices()) {
        return absl::InvalidArgumentError(
            absl::StrFormat("%s: face %d refers to vertex %d, outside [0, %d)", mesh.name,
                            f, v, mesh.num_vertices()));
      }
    }
  }
  return absl::OkStatus();
}

}  // namespace

absl::Status PreprocessOptions::Validate() const {
  if (num_samples < 2 || num_samples > 8192) {
    return absl::InvalidArgumentError(
        absl::StrFormat("num_samples must be in [2, 8192] (the M x M matrix of 8192 "
                        "samples is 256 MB), got %d",
                        num_samples));
  }
  if (metric != Metric::kGeodesic && metric != Metric::kEuclidean) {
    return absl::InvalidArgumentError("unknown metric");
  }
  return absl::OkStatus();
}

absl::StatusOr<Shape> PreprocessShape(TriangleMesh mesh,
                                      const PreprocessOptions& options) {
  CMAPS_RETURN_IF_ERROR(options.Validate());
  CMAPS_RETURN_IF_ERROR(CheckMesh(mesh));

  const std::vector<int> component = ConnectedComponents(mesh);
  std::vector<int> main;
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    if (component[v] == 0) main.push_back(v);
  }
  if (main.size() < 2) {
    return absl::InvalidArgumentError(
        absl::StrFormat("%s: the main component has %d vertices, at least 2 are needed",
                        mesh.name, main.size()));
  }
  const double area = ComponentAreas(mesh, component)[0];
  if (!(area > 0.0) || !std::isfinite(area)) {
    return absl::InvalidArgumentError(
        absl::StrFormat("%s: the main component has no area (%g)", mesh.name, area));
  }

  Shape shape;
  shape.name = mesh.name;
  shape.metric = options.metric;
  shape.area = area;
  shape.scale = std::sqrt(area);
  const FarthestPointSamplingOptions fps_options{
      .num_samples = std::min<int>(options.num_samples, static_cast<int>(main.size()))};

  if (options.metric == Metric::kGeodesic) {
    absl::StatusOr<GeodesicDistance> geodesic = GeodesicDistance::Create(mesh);
    if (!geodesic.ok()) return geodesic.status();
    absl::StatusOr<FarthestPointSamples> fps =
        GeodesicFarthestPointSampling(*geodesic, main, fps_options);
    if (!fps.ok()) return fps.status();
    shape.samples = std::move(fps->samples);
    GeodesicResult matrix = GeodesicMatrix(*geodesic, shape.samples, shape.scale);
    shape.distances = std::move(matrix.distances);
    shape.vertex_to_sample = std::move(matrix.vertex_to_sample);
  } else {
    absl::StatusOr<FarthestPointSamples> fps =
        EuclideanFarthestPointSampling(mesh.vertices, main, fps_options);
    if (!fps.ok()) return fps.status();
    shape.samples = std::move(fps->samples);
    shape.distances = EuclideanMatrix(mesh.vertices, shape.samples, shape.scale);
    shape.vertex_to_sample = std::move(fps->nearest_sample);
  }

  // Symmetrise ((D + D^T) / 2: fast marching is not exactly symmetric), zero diagonal.
  const int m = shape.num_samples();
  for (int i = 0; i < m; ++i) {
    shape.distances(i, i) = 0.0f;
    for (int j = i + 1; j < m; ++j) {
      const float d = 0.5f * (shape.distances(i, j) + shape.distances(j, i));
      shape.distances(i, j) = shape.distances(j, i) = d;
    }
  }
  if (!shape.distances.allFinite()) {
    return absl::InternalError(
        absl::StrFormat("%s: a distance between samples is not finite", mesh.name));
  }
  shape.max_distance = m > 0 ? shape.distances.maxCoeff() : 0.0;

  // Vertices off the main component (other components, unreferenced vertices) take the
  // sample of the nearest main-component vertex in space.
  if (static_cast<int>(main.size()) < mesh.num_vertices()) {
    const internal::NearestPoint nearest(mesh.vertices, main);
    for (int v = 0; v < mesh.num_vertices(); ++v) {
      if (component[v] == 0) continue;
      shape.vertex_to_sample[v] =
          shape.vertex_to_sample[nearest.Nearest(mesh.vertices.row(v).transpose())];
    }
  }
  shape.mesh = std::move(mesh);
  return shape;
}

std::vector<int> SampleCounts(std::span<const Shape> shapes) {
  std::vector<int> out;
  out.reserve(shapes.size());
  for (const Shape& shape : shapes) out.push_back(shape.num_samples());
  return out;
}

double CollectionSigma(std::span<const Shape> shapes) {
  if (shapes.empty()) return 0.0;
  double sum = 0.0;
  for (const Shape& shape : shapes) sum += shape.max_distance;
  return 0.05 * sum / static_cast<double>(shapes.size());
}

}  // namespace cmaps
