// Generation of the default collection: figure, per-shape remeshing and pose, ground
// truth through template points; and writing it in the faust5k layout.
#include "cmaps/collection/default_collection.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>
#include <system_error>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "cmaps/base/status_macros.h"
#include "cmaps/mesh/off_writer.h"
#include "collection/internal/figure.h"
#include "collection/internal/icosphere.h"
#include "collection/internal/pose.h"
#include "collection/internal/random.h"
#include "collection/internal/sphere_remesher.h"

namespace cmaps {
namespace {

using collection_internal::Adjacency;
using collection_internal::BodyPlan;
using collection_internal::Figure;
using collection_internal::Icosphere;
using collection_internal::MixSeed;
using collection_internal::PosedFigure;
using collection_internal::PoseOptions;
using collection_internal::Random;
using collection_internal::SphereMesh;

constexpr int kStartFrequency = 16;  // icosphere each shape's remeshing starts from
constexpr int kRemeshIterations = 5;
constexpr int kSamplingFrequency = 40;  // fine icosphere for area and template sampling
constexpr uint64_t kTemplateStream = 0;
constexpr uint64_t kShapeStream = 1000;

// Template points: uniform on the rest surface (area-weighted triangles of a fine
// icosphere, uniform barycentric), the first half on the side x >= 0 of the
// parameter sphere and the second half their mirror images, so the set is closed
// under the reflection. An odd K puts its last point on the symmetry plane.
std::vector<Eigen::Vector3d> TemplatePoints(const Figure& figure, int count,
                                            uint64_t seed, std::vector<int>& mirror) {
  const Icosphere fine(kSamplingFrequency);
  const Eigen::MatrixX3d& p = fine.vertices();
  const Eigen::MatrixX3i& f = fine.faces();
  std::vector<double> cumulative(f.rows());
  double total = 0.0;
  for (int t = 0; t < f.rows(); ++t) {
    const Eigen::Vector3d a = figure.Position(p.row(f(t, 0)).transpose());
    const Eigen::Vector3d b = figure.Position(p.row(f(t, 1)).transpose());
    const Eigen::Vector3d c = figure.Position(p.row(f(t, 2)).transpose());
    total += 0.5 * (b - a).cross(c - a).norm();
    cumulative[t] = total;
  }
  Random random(MixSeed(seed, kTemplateStream));
  auto sample = [&]() -> Eigen::Vector3d {
    const double r = random.Uniform() * total;
    const int t = static_cast<int>(std::min<std::ptrdiff_t>(
        std::lower_bound(cumulative.begin(), cumulative.end(), r) - cumulative.begin(),
        f.rows() - 1));
    double u = random.Uniform(), v = random.Uniform();
    if (u + v > 1.0) {
      u = 1.0 - u;
      v = 1.0 - v;
    }
    const Eigen::Vector3d q = (1.0 - u - v) * p.row(f(t, 0)).transpose() +
                              u * p.row(f(t, 1)).transpose() +
                              v * p.row(f(t, 2)).transpose();
    return q.normalized();
  };
  const int half = count / 2;
  std::vector<Eigen::Vector3d> points(count);
  mirror.resize(count);
  for (int k = 0; k < half; ++k) {
    Eigen::Vector3d q = sample();
    if (q.x() < 0.0) q = collection_internal::Mirror(q);
    points[k] = q;
    points[k + half] = collection_internal::Mirror(q);
    mirror[k] = k + half;
    mirror[k + half] = k;
  }
  if (count % 2 == 1) {
    Eigen::Vector3d q = sample();
    q.x() = 0.0;
    points[count - 1] =
        q.norm() > 0 ? Eigen::Vector3d(q.normalized()) : Eigen::Vector3d::UnitY();
    mirror[count - 1] = count - 1;
  }
  return points;
}

double RestArea(const Figure& figure) {
  const Icosphere fine(kSamplingFrequency);
  double area = 0.0;
  for (int t = 0; t < fine.faces().rows(); ++t) {
    const Eigen::Vector3d a =
        figure.Position(fine.vertices().row(fine.faces()(t, 0)).transpose());
    const Eigen::Vector3d b =
        figure.Position(fine.vertices().row(fine.faces()(t, 1)).transpose());
    const Eigen::Vector3d c =
        figure.Position(fine.vertices().row(fine.faces()(t, 2)).transpose());
    area += 0.5 * (b - a).cross(c - a).norm();
  }
  return area;
}

struct ShapeResult {
  TriangleMesh mesh;
  ShapeGroundTruth truth;
  Eigen::MatrixX3d template_positions;
  bool symmetric = false;
};

ShapeResult MakeShape(const Figure& figure, const Icosphere& start, double rest_area,
                      const std::vector<Eigen::Vector3d>& template_points,
                      const std::vector<int>& template_mirror,
                      const DefaultCollectionOptions& options, int index) {
  Random random(MixSeed(options.seed, kShapeStream + static_cast<uint64_t>(index)));
  const int target = options.min_vertices +
                     random.UniformInt(options.max_vertices - options.min_vertices + 1);

  // Mesh the rest surface on its own: the start icosphere under a random rotation of
  // the parameter domain, remeshed to edge length L; #V ~ 2 A / (sqrt(3) L^2) for
  // equilateral triangles.
  const Eigen::Matrix3d rotation = random.Rotation();
  const SphereMesh initial{start.vertices() * rotation.transpose(), start.faces()};
  collection_internal::RemeshOptions remesh;
  remesh.target_edge = std::sqrt(2.0 * rest_area / (std::sqrt(3.0) * target));
  remesh.iterations = kRemeshIterations;
  const SphereMesh sphere = collection_internal::RemeshIsotropic(
      initial, [&figure](const Eigen::Vector3d& u) { return figure.Position(u); },
      remesh);

  ShapeResult result;
  PoseOptions pose;
  pose.amplitude = options.pose_amplitude;
  pose.symmetric = index % 4 == 0;
  pose.similarity = options.random_similarity;
  result.symmetric = pose.symmetric;
  const PosedFigure posed(figure, pose, random);

  const int n = static_cast<int>(sphere.params.rows());
  Eigen::MatrixX3d positions(n, 3);
  for (int v = 0; v < n; ++v)
    positions.row(v) = posed.Position(sphere.params.row(v).transpose());

  // Ground truth: the vertex nearest to the template point in the parameter domain,
  // refined by walking along edges to the vertex nearest in space to the template
  // point's exact position on this posed surface.
  const Adjacency adjacency = collection_internal::BuildAdjacency(n, sphere.faces);
  const int num_points = static_cast<int>(template_points.size());
  std::vector<int> nearest(num_points);
  result.template_positions.resize(num_points, 3);
  for (int k = 0; k < num_points; ++k) {
    const Eigen::Vector3d& q = template_points[k];
    Eigen::Index best = 0;
    (sphere.params * q).maxCoeff(&best);
    const Eigen::Vector3d target_point = posed.Position(q);
    result.template_positions.row(k) = target_point.transpose();
    int current = static_cast<int>(best);
    double current_distance = (positions.row(current).transpose() - target_point).norm();
    for (bool moved = true; moved;) {
      moved = false;
      for (int e = adjacency.offsets[current]; e < adjacency.offsets[current + 1]; ++e) {
        const int w = adjacency.ids[e];
        const double d = (positions.row(w).transpose() - target_point).norm();
        if (d < current_distance) {
          current = w;
          current_distance = d;
          moved = true;
        }
      }
    }
    nearest[k] = current;
  }

  // Vertex order: shuffled (Fisher-Yates) unless asked otherwise.
  std::vector<int> new_id(n);
  std::iota(new_id.begin(), new_id.end(), 0);
  if (options.shuffle_vertices) {
    for (int i = n - 1; i > 0; --i)
      std::swap(new_id[i], new_id[random.UniformInt(i + 1)]);
  }
  result.mesh.name = FigureName(index, options.num_shapes);
  result.mesh.vertices.resize(n, 3);
  for (int v = 0; v < n; ++v) result.mesh.vertices.row(new_id[v]) = positions.row(v);
  result.mesh.faces.resize(sphere.faces.rows(), 3);
  for (int f = 0; f < sphere.faces.rows(); ++f) {
    for (int c = 0; c < 3; ++c) result.mesh.faces(f, c) = new_id[sphere.faces(f, c)];
  }
  result.truth.template_to_vertex.resize(num_points);
  std::vector<int> mirrored(num_points);
  for (int k = 0; k < num_points; ++k) {
    result.truth.template_to_vertex[k] = new_id[nearest[k]];
    mirrored[k] = new_id[nearest[template_mirror[k]]];
  }
  result.truth.template_to_vertex_mirrored = std::move(mirrored);
  return result;
}

}  // namespace

std::string FigureName(int index, int num_shapes) {
  const int digits = static_cast<int>(std::to_string(std::max(num_shapes - 1, 0)).size());
  return absl::StrFormat("figure_%0*d", std::max(digits, 2), index);
}

absl::Status DefaultCollectionOptions::Validate() const {
  if (num_shapes < 8 || num_shapes > 1000) {
    return absl::InvalidArgumentError(
        absl::StrCat("num_shapes must be within 8..1000, got ", num_shapes));
  }
  if (num_template_points < 1 || num_template_points > 100000) {
    return absl::InvalidArgumentError(absl::StrCat(
        "num_template_points must be within 1..100000, got ", num_template_points));
  }
  if (min_vertices < 200 || max_vertices > 50000 || min_vertices > max_vertices) {
    return absl::InvalidArgumentError(
        absl::StrCat("need 200 <= min_vertices <= max_vertices <= 50000, got ",
                     min_vertices, " and ", max_vertices));
  }
  if (!(pose_amplitude >= 0.0 && pose_amplitude <= 1.5)) {
    return absl::InvalidArgumentError(
        absl::StrCat("pose_amplitude must be within 0..1.5, got ", pose_amplitude));
  }
  if (figure != FigureKind::kHumanoid && figure != FigureKind::kQuadruped) {
    return absl::InvalidArgumentError("unknown figure kind");
  }
  return absl::OkStatus();
}

absl::StatusOr<GeneratedCollection> GenerateDefaultCollection(
    const DefaultCollectionOptions& options) {
  CMAPS_RETURN_IF_ERROR(options.Validate());
  const Figure figure(options.figure == FigureKind::kHumanoid ? BodyPlan::kHumanoid
                                                              : BodyPlan::kQuadruped);
  const double rest_area = RestArea(figure);
  GeneratedCollection collection;
  const std::vector<Eigen::Vector3d> template_points = TemplatePoints(
      figure, options.num_template_points, options.seed, collection.template_mirror);
  const Icosphere start(kStartFrequency);

  // Shapes are independent (one random stream each), so the loop runs in parallel
  // and the result does not depend on the number of threads.
  std::vector<ShapeResult> shapes(options.num_shapes);
#pragma omp parallel for schedule(dynamic, 1)
  for (int i = 0; i < options.num_shapes; ++i) {
    shapes[i] = MakeShape(figure, start, rest_area, template_points,
                          collection.template_mirror, options, i);
  }
  for (ShapeResult& shape : shapes) {
    collection.meshes.push_back(std::move(shape.mesh));
    collection.ground_truth.push_back(std::move(shape.truth));
    collection.template_positions.push_back(std::move(shape.template_positions));
    collection.symmetric_pose.push_back(shape.symmetric);
  }
  return collection;
}

absl::Status WriteCollection(const GeneratedCollection& collection,
                             const std::filesystem::path& dir) {
  if (collection.ground_truth.size() != collection.meshes.size()) {
    return absl::InvalidArgumentError(
        absl::StrCat(collection.meshes.size(), " meshes but ",
                     collection.ground_truth.size(), " ground truths"));
  }
  std::error_code error;
  std::filesystem::create_directories(dir / "corres", error);
  if (error) {
    return absl::UnavailableError(
        absl::StrCat("cannot create ", (dir / "corres").string(), ": ", error.message()));
  }
  for (size_t s = 0; s < collection.meshes.size(); ++s) {
    const TriangleMesh& mesh = collection.meshes[s];
    const ShapeGroundTruth& truth = collection.ground_truth[s];
    if (mesh.name.empty() || mesh.name.find_first_of("/\\") != std::string::npos ||
        mesh.name == "." || mesh.name == "..") {
      return absl::InvalidArgumentError(
          absl::StrCat("bad shape name \"", mesh.name, "\""));
    }
    for (const int v : truth.template_to_vertex) {
      if (v < 0 || v >= mesh.num_vertices()) {
        return absl::InvalidArgumentError(
            absl::StrCat(mesh.name, ": ground-truth vertex ", v, " out of range"));
      }
    }
    CMAPS_RETURN_IF_ERROR(WriteOff(mesh, dir / (mesh.name + ".off")));
    CMAPS_RETURN_IF_ERROR(
        WriteVts(truth.template_to_vertex, dir / "corres" / (mesh.name + ".vts")));
    if (truth.template_to_vertex_mirrored.has_value()) {
      CMAPS_RETURN_IF_ERROR(WriteVts(*truth.template_to_vertex_mirrored,
                                     dir / "corres" / (mesh.name + ".sym.vts")));
    }
  }
  return absl::OkStatus();
}

}  // namespace cmaps
