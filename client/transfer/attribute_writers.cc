#include "transfer/attribute_writers.h"

#include <algorithm>
#include <cmath>

#include "absl/strings/ascii.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "cmaps/base/atomic_file.h"

namespace cmaps::cli {
namespace {

std::vector<std::string> ColumnNames(const AttributeChannel& channel) {
  switch (channel.kind) {
    case AttributeKind::kColor:
      return {"red", "green", "blue"};
    case AttributeKind::kUv:
      return {"u", "v"};
    case AttributeKind::kLabel:
      return {"label"};
    case AttributeKind::kScalar:
      return {channel.name.empty() ? std::string("value") : channel.name};
    case AttributeKind::kVector:
      break;
  }
  std::vector<std::string> names;
  for (int c = 0; c < channel.components; ++c)
    names.push_back(absl::StrCat(channel.name.empty() ? "value" : channel.name, "_", c));
  return names;
}

// Row v's values, comma-separated.
std::string Values(const AttributeChannel& channel, int64_t v, char separator) {
  if (channel.kind == AttributeKind::kLabel) return absl::StrCat(channel.labels[v]);
  std::string row;
  for (int c = 0; c < channel.components; ++c) {
    absl::StrAppendFormat(&row, "%s%.17g", c ? std::string(1, separator) : "",
                          channel.values[v * channel.components + c]);
  }
  return row;
}

std::string PropertyName(const std::string& column) {
  // "red", "green", "blue" are the display colour; the values get their own names.
  if (column == "red" || column == "green" || column == "blue")
    return absl::StrCat("value_", column);
  return column;
}

int Byte(double v) {
  return static_cast<int>(std::lround(std::clamp(v, 0.0, 1.0) * 255));
}

}  // namespace

std::string AttributeCsv(const AttributeChannel& channel) {
  std::string csv = "vertex";
  for (const std::string& name : ColumnNames(channel)) absl::StrAppend(&csv, ",", name);
  csv.push_back('\n');
  for (int64_t v = 0; v < channel.num_vertices(); ++v)
    absl::StrAppend(&csv, v, ",", Values(channel, v, ','), "\n");
  return csv;
}

std::string PlyWithAttribute(const TriangleMesh& mesh, const AttributeChannel& channel,
                             const std::vector<Rgb>& colors) {
  const bool labels = channel.kind == AttributeKind::kLabel;
  std::string ply = absl::StrFormat(
      "ply\nformat ascii 1.0\ncomment written by cmaps transfer: channel '%s'\n"
      "element vertex %d\nproperty double x\nproperty double y\nproperty double z\n"
      "property uchar red\nproperty uchar green\nproperty uchar blue\n",
      channel.name, mesh.num_vertices());
  // Colours are already the red/green/blue properties.
  const bool extra = channel.kind != AttributeKind::kColor;
  for (const std::string& column : ColumnNames(channel)) {
    if (!extra) break;
    absl::StrAppend(&ply, "property ", labels ? "int " : "double ", PropertyName(column),
                    "\n");
  }
  absl::StrAppendFormat(&ply,
                        "element face %d\nproperty list uchar int vertex_indices\n"
                        "end_header\n",
                        mesh.num_faces());
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    absl::StrAppendFormat(&ply, "%.17g %.17g %.17g %d %d %d", mesh.vertices(v, 0),
                          mesh.vertices(v, 1), mesh.vertices(v, 2), Byte(colors[v].r),
                          Byte(colors[v].g), Byte(colors[v].b));
    if (extra) absl::StrAppend(&ply, " ", Values(channel, v, ' '));
    ply.push_back('\n');
  }
  for (int f = 0; f < mesh.num_faces(); ++f) {
    absl::StrAppend(&ply, "3 ", mesh.faces(f, 0), " ", mesh.faces(f, 1), " ",
                    mesh.faces(f, 2), "\n");
  }
  return ply;
}

absl::StatusOr<std::string> ObjWithUvs(const TriangleMesh& mesh,
                                       const AttributeChannel& channel) {
  if (channel.kind != AttributeKind::kUv) {
    return absl::InvalidArgumentError(
        "an .obj output holds UVs only; write other attributes as .ply or .csv");
  }
  std::string obj = absl::StrCat("# written by cmaps transfer: channel '", channel.name,
                                 "', vt k is the UV of vertex k\n");
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    absl::StrAppendFormat(&obj, "v %.17g %.17g %.17g\n", mesh.vertices(v, 0),
                          mesh.vertices(v, 1), mesh.vertices(v, 2));
  }
  for (int v = 0; v < mesh.num_vertices(); ++v)
    absl::StrAppend(&obj, "vt ", Values(channel, v, ' '), "\n");
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const int a = mesh.faces(f, 0) + 1, b = mesh.faces(f, 1) + 1,
              c = mesh.faces(f, 2) + 1;
    absl::StrAppend(&obj, "f ", a, "/", a, " ", b, "/", b, " ", c, "/", c, "\n");
  }
  return obj;
}

absl::Status WriteTransferredAttribute(const std::filesystem::path& path,
                                       const TriangleMesh* mesh,
                                       const AttributeChannel& channel,
                                       const std::vector<Rgb>& colors) {
  const std::string extension = absl::AsciiStrToLower(path.extension().string());
  if (extension == ".csv") return WriteFileAtomically(path, AttributeCsv(channel));
  if (extension != ".ply" && extension != ".obj") {
    return absl::InvalidArgumentError(
        absl::StrCat("--out ", path.string(), ": must end in .ply, .obj or .csv"));
  }
  if (mesh == nullptr) {
    return absl::FailedPreconditionError(
        absl::StrCat("--out ", path.string(),
                     ": writing the target mesh needs the target's mesh "
                     "file (--target-mesh)"));
  }
  if (extension == ".ply")
    return WriteFileAtomically(path, PlyWithAttribute(*mesh, channel, colors));
  absl::StatusOr<std::string> obj = ObjWithUvs(*mesh, channel);
  if (!obj.ok()) return obj.status();
  return WriteFileAtomically(path, *obj);
}

}  // namespace cmaps::cli
