#include "mesh/internal/mesh_builder.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "absl/strings/str_cat.h"

namespace cmaps::mesh_internal {

absl::Status CheckDeclaredCounts(absl::Span<const DeclaredRecords> records,
                                 int64_t available_bytes) {
  available_bytes = std::max<int64_t>(available_bytes, 0);
  auto fits_alone = [&](const DeclaredRecords& r) {
    return r.min_bytes <= 0 || r.count <= available_bytes / r.min_bytes;
  };
  // Bytes of the kinds that fit alone (each at most available_bytes, so a handful of
  // them cannot overflow).
  int64_t total = 0;
  bool all_fit = true;
  for (const DeclaredRecords& r : records) {
    if (!fits_alone(r)) {
      all_fit = false;
    } else if (r.min_bytes > 0) {
      total += r.count * r.min_bytes;
    }
  }
  if (all_fit && total <= available_bytes) return absl::OkStatus();
  // Blame the first kind that does not fit alone, else the last kind (usually the
  // faces, after the vertices); "at most" leaves room for the others that fit.
  size_t blame = records.size();
  for (size_t i = 0; i < records.size() && blame == records.size(); ++i) {
    if (!fits_alone(records[i])) blame = i;
  }
  if (blame == records.size()) {
    while (blame > 0 &&
           (records[blame - 1].min_bytes <= 0 || records[blame - 1].count <= 0)) {
      --blame;
    }
    if (blame == 0) return absl::OkStatus();  // unreachable: total > 0 needs a term
    --blame;
  }
  const DeclaredRecords& r = records[blame];
  const int64_t others = total - (fits_alone(r) ? r.count * r.min_bytes : 0);
  const int64_t at_most = std::max<int64_t>(available_bytes - others, 0) / r.min_bytes;
  return absl::InvalidArgumentError(absl::StrCat("header declares ", r.count, " ", r.what,
                                                 " but the file can hold at most ",
                                                 at_most));
}

absl::Status MeshBuilder::CheckLimits(int64_t vertices, int64_t faces) const {
  if (vertices > options_.max_vertices) {
    return absl::ResourceExhaustedError(
        absl::StrCat("header declares ", vertices,
                     " vertices, more than max_vertices = ", options_.max_vertices));
  }
  if (faces > options_.max_faces) {
    return absl::ResourceExhaustedError(absl::StrCat(
        "header declares ", faces, " faces, more than max_faces = ", options_.max_faces));
  }
  return absl::OkStatus();
}

void MeshBuilder::Reserve(int64_t vertices, int64_t faces) {
  vertices = std::clamp<int64_t>(vertices, 0, options_.max_vertices);
  faces = std::clamp<int64_t>(faces, 0, options_.max_faces);
  xyz_.reserve(static_cast<size_t>(3 * vertices));
  triangles_.reserve(static_cast<size_t>(3 * faces));
}

absl::Status MeshBuilder::AddVertex(double x, double y, double z) {
  if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z)) {
    return absl::InvalidArgumentError(absl::StrCat("vertex ", num_vertices(),
                                                   " has a non-finite coordinate (", x,
                                                   " ", y, " ", z, ")"));
  }
  if (num_vertices() >= options_.max_vertices) {
    return absl::ResourceExhaustedError(
        absl::StrCat("more than max_vertices = ", options_.max_vertices, " vertices"));
  }
  xyz_.push_back(x);
  xyz_.push_back(y);
  xyz_.push_back(z);
  return absl::OkStatus();
}

absl::Status MeshBuilder::AddFace(absl::Span<const int64_t> ids) {
  const int64_t face = input_faces_;
  if (ids.size() < 3) {
    return absl::InvalidArgumentError(absl::StrCat(
        "face ", face, " has ", ids.size(), " vertices (a face needs at least 3)"));
  }
  for (const int64_t id : ids) {
    if (id < 0) {
      return absl::InvalidArgumentError(
          absl::StrCat("face ", face, " has a negative vertex id ", id));
    }
    if (id >= options_.max_vertices) {
      return absl::InvalidArgumentError(
          absl::StrCat("face ", face, " references vertex ", id,
                       ", beyond max_vertices = ", options_.max_vertices));
    }
    if (id > max_id_) {
      max_id_ = id;
      max_id_face_ = face;
    }
  }
  const int64_t new_triangles = static_cast<int64_t>(ids.size()) - 2;
  if (static_cast<int64_t>(triangles_.size() / 3) + new_triangles > options_.max_faces) {
    return absl::ResourceExhaustedError(
        absl::StrCat("more than max_faces = ", options_.max_faces, " triangles"));
  }
  for (size_t i = 1; i + 1 < ids.size(); ++i) {
    triangles_.push_back(static_cast<int>(ids[0]));
    triangles_.push_back(static_cast<int>(ids[i]));
    triangles_.push_back(static_cast<int>(ids[i + 1]));
  }
  ++input_faces_;
  if (ids.size() > 3) ++polygons_triangulated_;
  return absl::OkStatus();
}

absl::Status MeshBuilder::Finish() const {
  if (max_id_ >= num_vertices()) {
    return absl::InvalidArgumentError(absl::StrCat(
        "face ", max_id_face_, " references vertex ", max_id_, " but the file has ",
        num_vertices(), " vertices (ids are 0-based)"));
  }
  return absl::OkStatus();
}

TriangleMesh MeshBuilder::TakeMesh(std::string name) {
  using RowMajorX3d = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
  using RowMajorX3i = Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor>;
  TriangleMesh mesh;
  mesh.name = std::move(name);
  mesh.vertices = Eigen::Map<const RowMajorX3d>(xyz_.data(), num_vertices(), 3);
  mesh.faces = Eigen::Map<const RowMajorX3i>(
      triangles_.data(), static_cast<Eigen::Index>(triangles_.size() / 3), 3);
  std::vector<double>().swap(xyz_);
  std::vector<int>().swap(triangles_);
  return mesh;
}

}  // namespace cmaps::mesh_internal
