#include "cmaps/mesh/ply_properties.h"

#include <filesystem>
#include <utility>

#include "absl/strings/str_cat.h"
#include "cmaps/base/status_macros.h"
#include "mesh/internal/file_checks.h"
#include "mesh/internal/ply_body.h"
#include "mesh/internal/ply_header.h"

namespace cmaps {
namespace {

using mesh_internal::PlyElement;
using mesh_internal::PlyHeader;
using mesh_internal::PlyRecord;
using mesh_internal::PlyUse;

std::string FileOf(std::string_view file_name) {
  return std::filesystem::path(file_name).filename().string();
}

// The header of `data` and the index of its vertex element.
absl::Status ParseHeader(absl::string_view data, PlyHeader* header, int* vertex) {
  CMAPS_RETURN_IF_ERROR(mesh_internal::ParsePlyHeader(data, header));
  CMAPS_RETURN_IF_ERROR(mesh_internal::FindPlyElement(*header, "vertex", vertex));
  if (*vertex < 0) return absl::InvalidArgumentError("no vertex element");
  return absl::OkStatus();
}

// The vertex property index of each of `names`. A name the header declares twice
// means its last declaration, as for the mesh reader's x, y and z.
absl::StatusOr<std::vector<int>> FindColumns(const PlyElement& vertex,
                                             absl::Span<const std::string> names) {
  std::vector<int> columns;
  for (const std::string& name : names) {
    // Distinct names: a repeated one would multiply the values kept per vertex byte.
    for (const std::string& before : names.subspan(0, columns.size())) {
      if (before == name) {
        return absl::InvalidArgumentError(
            absl::StrCat("vertex property ", name, " is asked for twice"));
      }
    }
    int column = -1;
    for (int p = 0; p < static_cast<int>(vertex.properties.size()); ++p) {
      if (vertex.properties[p].name == name) column = p;
    }
    if (column < 0) {
      return absl::InvalidArgumentError(
          absl::StrCat("the vertex element has no property ", name));
    }
    if (vertex.properties[column].is_list) {
      return absl::InvalidArgumentError(
          absl::StrCat("vertex property ", name, " is a list"));
    }
    columns.push_back(column);
  }
  return columns;
}

// The requested columns of every vertex record, as the body is read.
class ValuesSink : public mesh_internal::PlyRecordSink {
 public:
  ValuesSink(int vertex, std::vector<int> columns, std::vector<double>* values)
      : vertex_(vertex), columns_(std::move(columns)), values_(values) {}

  PlyUse Use(int element, int property) const override {
    if (element != vertex_) return PlyUse::kSkip;
    for (const int column : columns_) {
      if (column == property) return PlyUse::kScalar;
    }
    return PlyUse::kSkip;
  }
  absl::Status Take(int element, int64_t, const PlyRecord& record) override {
    if (element != vertex_) return absl::OkStatus();
    for (const int column : columns_) values_->push_back(record.scalars[column]);
    return absl::OkStatus();
  }

 private:
  const int vertex_;
  const std::vector<int> columns_;
  std::vector<double>* values_;
};

absl::StatusOr<PlyVertexValues> ReadValues(absl::string_view data,
                                           absl::Span<const std::string> names,
                                           const MeshLoadOptions& options) {
  PlyHeader header;
  int vertex = -1;
  CMAPS_RETURN_IF_ERROR(ParseHeader(data, &header, &vertex));
  const PlyElement& element = header.elements[vertex];
  CMAPS_ASSIGN_OR_RETURN(std::vector<int> columns, FindColumns(element, names));
  CMAPS_RETURN_IF_ERROR(mesh_internal::CheckPlyBody(header, data));
  if (element.count > options.max_vertices) {
    return absl::ResourceExhaustedError(
        absl::StrCat("header declares ", element.count,
                     " vertices, more than max_vertices = ", options.max_vertices));
  }
  PlyVertexValues out;
  out.num_vertices = element.count;
  for (const int column : columns) out.types.push_back(element.properties[column].type);
  // Checked above: the count fits in the file and the limits.
  out.values.reserve(static_cast<size_t>(element.count) * columns.size());
  ValuesSink sink(vertex, std::move(columns), &out.values);
  CMAPS_RETURN_IF_ERROR(mesh_internal::ReadPlyBody(header, data, &sink));
  return out;
}

}  // namespace

absl::StatusOr<std::vector<PlyProperty>> ListPlyVertexProperties(
    std::string_view bytes, std::string_view file_name) {
  PlyHeader header;
  int vertex = -1;
  // Debian's Abseil has its own string_view type.
  if (absl::Status s =
          ParseHeader(absl::string_view(bytes.data(), bytes.size()), &header, &vertex);
      !s.ok()) {
    return mesh_internal::InFile(FileOf(file_name), s);
  }
  std::vector<PlyProperty> properties;
  for (const auto& p : header.elements[vertex].properties) {
    properties.push_back({p.name, p.is_list, p.type});
  }
  return properties;
}

absl::StatusOr<PlyVertexValues> ReadPlyVertexProperties(
    std::string_view bytes, std::string_view file_name,
    absl::Span<const std::string> names, const MeshLoadOptions& options) {
  CMAPS_RETURN_IF_ERROR(mesh_internal::CheckOptions(options));
  const std::string file = FileOf(file_name);
  CMAPS_RETURN_IF_ERROR(mesh_internal::CheckSize(file, bytes.size(), options));
  absl::StatusOr<PlyVertexValues> values =
      ReadValues(absl::string_view(bytes.data(), bytes.size()), names, options);
  if (!values.ok()) return mesh_internal::InFile(file, values.status());
  return values;
}

}  // namespace cmaps
