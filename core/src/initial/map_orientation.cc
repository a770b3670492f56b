#include "cmaps/initial/map_orientation.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numeric>

namespace cmaps {
namespace {

// Area-weighted vertex normals of the oriented faces, normalised.
Eigen::MatrixX3d VertexNormals(const CotanLaplacian& laplacian) {
  Eigen::MatrixX3d normals = Eigen::MatrixX3d::Zero(laplacian.num_vertices(), 3);
  for (Eigen::Index f = 0; f < laplacian.faces.rows(); ++f) {
    const Eigen::RowVector3d a = laplacian.vertices.row(laplacian.faces(f, 0));
    const Eigen::RowVector3d b = laplacian.vertices.row(laplacian.faces(f, 1));
    const Eigen::RowVector3d c = laplacian.vertices.row(laplacian.faces(f, 2));
    const Eigen::RowVector3d n = (b - a).cross(c - a);  // twice the area times n
    for (int k = 0; k < 3; ++k) normals.row(laplacian.faces(f, k)) += n;
  }
  for (Eigen::Index v = 0; v < normals.rows(); ++v) {
    const double norm = normals.row(v).norm();
    if (norm > 0.0) normals.row(v) /= norm;
  }
  return normals;
}

// The kNeighbors samples nearest to `a` by the shape's distances.
std::array<int, SampleFrames::kNeighbors> NearestSamples(const Eigen::MatrixXf& distances,
                                                         int a, std::vector<int>& order) {
  std::iota(order.begin(), order.end(), 0);
  std::swap(order[a], order.back());  // a itself is never its own neighbour
  const int count = std::min<int>(SampleFrames::kNeighbors, order.size() - 1);
  std::partial_sort(order.begin(), order.begin() + count, order.end() - 1,
                    [&](int x, int y) { return distances(a, x) < distances(a, y); });
  std::array<int, SampleFrames::kNeighbors> out;
  out.fill(-1);
  std::copy_n(order.begin(), count, out.begin());
  return out;
}

// Orientation sign of the triangle (a, b, c) about the normal at a, and the sine of
// its angle at a in the tangent plane (0 for a degenerate triangle).
double SignedSine(const SampleFrames& frames, int a, int b, int c) {
  const Eigen::RowVector3d u = frames.positions.row(b) - frames.positions.row(a);
  const Eigen::RowVector3d v = frames.positions.row(c) - frames.positions.row(a);
  const double denominator = u.norm() * v.norm();
  if (denominator <= 0.0) return 0.0;
  return u.cross(v).dot(frames.normals.row(a)) / denominator;
}

}  // namespace

SampleFrames ComputeSampleFrames(const Shape& shape, const CotanLaplacian& laplacian) {
  const int m = shape.num_samples();
  const Eigen::MatrixX3d vertex_normals = VertexNormals(laplacian);
  SampleFrames frames;
  frames.positions = Eigen::MatrixX3d::Zero(m, 3);
  frames.normals = Eigen::MatrixX3d::Zero(m, 3);
  for (int s = 0; s < m; ++s) {
    const int vertex = shape.samples[s];
    const int local =
        vertex >= 0 && vertex < static_cast<int>(laplacian.vertex_to_component.size())
            ? laplacian.vertex_to_component[vertex]
            : -1;
    if (local < 0) continue;
    frames.positions.row(s) = laplacian.vertices.row(local);
    frames.normals.row(s) = vertex_normals.row(local);
  }
  frames.neighbors.resize(m);
  std::vector<int> order(m);
  std::vector<double> radii;
  for (int a = 0; a < m; ++a) {
    frames.neighbors[a] = NearestSamples(shape.distances, a, order);
    const int last =
        *std::find_if(frames.neighbors[a].rbegin(), frames.neighbors[a].rend(),
                      [](int b) { return b >= 0; });
    if (m > 1)
      radii.push_back((frames.positions.row(last) - frames.positions.row(a)).norm());
  }
  if (!radii.empty()) {
    std::nth_element(radii.begin(), radii.begin() + radii.size() / 2, radii.end());
    frames.neighbor_radius = radii[radii.size() / 2];
  }
  return frames;
}

OrientationScore MapOrientation(const SampleFrames& source, const SampleFrames& target,
                                const PointMap& map, double reach) {
  const double max_distance = reach * target.neighbor_radius;
  const int num_target = target.num_samples();
  auto image = [&](int s) {
    const int t = s >= 0 ? map[s] : kUnmapped;
    return t >= 0 && t < num_target ? t : kUnmapped;
  };
  auto near = [&](int x, int y) {
    return x != y &&
           (target.positions.row(x) - target.positions.row(y)).norm() <= max_distance;
  };
  double sum = 0.0, weight = 0.0;
  OrientationScore out;
  const int m = std::min<int>(source.num_samples(), map.size());
  for (int a = 0; a < m; ++a) {
    const int ta = image(a);
    if (ta == kUnmapped) continue;
    const auto& nb = source.neighbors[a];
    for (int i = 0; i < SampleFrames::kNeighbors; ++i) {
      const int tb = image(nb[i]);
      if (tb == kUnmapped || !near(ta, tb)) continue;
      for (int j = i + 1; j < SampleFrames::kNeighbors; ++j) {
        const int tc = image(nb[j]);
        if (tc == kUnmapped || tc == tb || !near(ta, tc)) continue;
        const double s = SignedSine(source, a, nb[i], nb[j]);
        const double t = SignedSine(target, ta, tb, tc);
        const double w = std::abs(s) * std::abs(t);
        if (w <= 0.0) continue;
        sum += w * (s * t > 0.0 ? 1.0 : -1.0);
        weight += w;
        ++out.triples;
      }
    }
  }
  out.score = weight > 0.0 ? sum / weight : 0.0;
  return out;
}

}  // namespace cmaps
