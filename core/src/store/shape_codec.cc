#include "cmaps/store/shape_codec.h"

#include <cmath>
#include <set>
#include <string>

#include "absl/strings/str_cat.h"
#include "cmaps/base/status_macros.h"
#include "cmaps/store/byte_io.h"

namespace cmaps {
namespace {

absl::Status Corrupt(const std::string& what) {
  return absl::DataLossError(absl::StrCat("shape section: ", what));
}

bool AllInRange(const std::vector<int32_t>& ids, int64_t end) {
  for (const int32_t id : ids) {
    if (id < 0 || id >= end) return false;
  }
  return true;
}

absl::StatusOr<Shape> DecodeShape(ByteReader& in) {
  Shape shape;
  CMAPS_ASSIGN_OR_RETURN(auto name, in.GetString());
  CMAPS_ASSIGN_OR_RETURN(auto metric, in.Get<uint8_t>());
  CMAPS_ASSIGN_OR_RETURN(auto area, in.Get<double>());
  CMAPS_ASSIGN_OR_RETURN(auto vertices, in.GetVector<double>());
  CMAPS_ASSIGN_OR_RETURN(auto faces, in.GetVector<int32_t>());
  CMAPS_ASSIGN_OR_RETURN(auto samples, in.GetVector<int32_t>());
  CMAPS_ASSIGN_OR_RETURN(auto vertex_to_sample, in.GetVector<int32_t>());
  CMAPS_ASSIGN_OR_RETURN(auto distances, in.GetVector<float>());
  shape.name = name;
  // Names identify shapes in CSVs, --pairs and the service's requests.
  if (name.empty()) return Corrupt("a shape has an empty name");
  if (metric > 1) return Corrupt(absl::StrCat(name, ": unknown metric"));
  if (!(area > 0.0) || !std::isfinite(area)) return Corrupt(absl::StrCat(name, ": area"));
  if (vertices.size() % 3 != 0 || faces.size() % 3 != 0) {
    return Corrupt(absl::StrCat(name, ": mesh arrays"));
  }
  const int64_t num_vertices = static_cast<int64_t>(vertices.size() / 3);
  const int64_t num_samples = static_cast<int64_t>(samples.size());
  if (!AllInRange(faces, num_vertices) || !AllInRange(samples, num_vertices) ||
      static_cast<int64_t>(vertex_to_sample.size()) != num_vertices ||
      !AllInRange(vertex_to_sample, num_samples) ||
      static_cast<int64_t>(distances.size()) != num_samples * num_samples) {
    return Corrupt(absl::StrCat(name, ": ids or sizes out of range"));
  }
  for (const float d : distances) {
    if (!(d >= 0.0f) || !std::isfinite(d))
      return Corrupt(absl::StrCat(name, ": distance"));
  }
  // Shape::distances is symmetric with a zero diagonal (shape.cc makes it so); the
  // sharpening and the quality terms read d(s, s') for d(s', s).
  for (int64_t a = 0; a < num_samples; ++a) {
    if (distances[a * num_samples + a] != 0.0f) {
      return Corrupt(absl::StrCat(name, ": distance matrix diagonal not zero"));
    }
    for (int64_t b = a + 1; b < num_samples; ++b) {
      if (distances[a * num_samples + b] != distances[b * num_samples + a]) {
        return Corrupt(absl::StrCat(name, ": distance matrix not symmetric"));
      }
    }
  }
  for (const double x : vertices) {
    if (!std::isfinite(x)) return Corrupt(absl::StrCat(name, ": vertex not finite"));
  }
  shape.metric = metric == 0 ? Metric::kGeodesic : Metric::kEuclidean;
  shape.area = area;
  shape.scale = std::sqrt(area);
  shape.mesh.name = name;
  shape.mesh.vertices =
      Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>>(
          vertices.data(), num_vertices, 3);
  shape.mesh.faces =
      Eigen::Map<const Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor>>(
          faces.data(), static_cast<Eigen::Index>(faces.size() / 3), 3);
  shape.samples.assign(samples.begin(), samples.end());
  shape.vertex_to_sample.assign(vertex_to_sample.begin(), vertex_to_sample.end());
  shape.distances =
      Eigen::Map<const Eigen::MatrixXf>(distances.data(), num_samples, num_samples);
  shape.max_distance = num_samples > 0 ? shape.distances.maxCoeff() : 0.0;
  return shape;
}

}  // namespace

std::string EncodeShapes(std::span<const Shape> shapes) {
  ByteWriter out;
  out.Put<uint64_t>(shapes.size());
  for (const Shape& shape : shapes) {
    out.PutString(shape.name);
    out.Put<uint8_t>(shape.metric == Metric::kGeodesic ? 0 : 1);
    out.Put<double>(shape.area);
    const Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> vertices =
        shape.mesh.vertices;
    const Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor> faces = shape.mesh.faces;
    out.Put<uint64_t>(vertices.size());
    out.PutArray(vertices.data(), vertices.size());
    out.Put<uint64_t>(faces.size());
    out.PutArray(faces.data(), faces.size());
    out.PutVector(shape.samples);
    out.PutVector(shape.vertex_to_sample);
    out.Put<uint64_t>(shape.distances.size());
    out.PutArray(shape.distances.data(), shape.distances.size());
  }
  return out.Release();
}

absl::StatusOr<std::vector<Shape>> DecodeShapes(std::string_view bytes) {
  ByteReader in(bytes);
  CMAPS_ASSIGN_OR_RETURN(auto count, in.Get<uint64_t>());
  if (count > in.remaining()) return Corrupt("shape count");
  std::vector<Shape> shapes;
  std::set<std::string> names;
  for (uint64_t i = 0; i < count; ++i) {
    absl::StatusOr<Shape> shape = DecodeShape(in);
    if (!shape.ok()) return shape.status();
    if (!names.insert(shape->name).second) {
      return Corrupt(absl::StrCat("two shapes are named ", shape->name));
    }
    shapes.push_back(*std::move(shape));
  }
  if (in.remaining() != 0) return Corrupt("trailing bytes");
  return shapes;
}

}  // namespace cmaps
