// The source attribute by file type, and the names of the attribute kinds.
#include <cstdint>

#include "absl/strings/ascii.h"
#include "absl/strings/str_cat.h"
#include "cmaps/base/input_file.h"
#include "cmaps/mesh/mesh_io.h"
#include "transfer/attribute_readers.h"

namespace cmaps::cli {
namespace {

constexpr struct {
  absl::string_view name;
  AttributeKind kind;
} kKinds[] = {{"scalar", AttributeKind::kScalar},
              {"vector", AttributeKind::kVector},
              {"color", AttributeKind::kColor},
              {"uv", AttributeKind::kUv},
              {"label", AttributeKind::kLabel}};

absl::StatusOr<std::string> ReadBytes(const std::filesystem::path& path) {
  // A FIFO or a device is refused by the open itself (base/input_file.h).
  constexpr uint64_t kMaxAttributeFileBytes = uint64_t{1} << 30;
  return ReadInputFile(path, path.string(), kMaxAttributeFileBytes);
}

}  // namespace

absl::StatusOr<AttributeKind> ParseAttributeKind(absl::string_view name) {
  for (const auto& k : kKinds) {
    if (k.name == name) return k.kind;
  }
  return absl::InvalidArgumentError(absl::StrCat(
      "--kind must be scalar, vector, color, uv or label, got '", name, "'"));
}

absl::string_view AttributeKindName(AttributeKind kind) {
  for (const auto& k : kKinds) {
    if (k.kind == kind) return k.name;
  }
  return "unknown";
}

absl::StatusOr<AttributeChannel> ReadSourceAttribute(
    const std::filesystem::path& path, int64_t vertices,
    std::optional<AttributeKind> csv_kind, std::optional<TriangleMesh>* mesh) {
  if (mesh != nullptr) mesh->reset();
  const std::string extension = absl::AsciiStrToLower(path.extension().string());
  if (extension != ".ply" && extension != ".obj" && extension != ".csv") {
    return absl::InvalidArgumentError(absl::StrCat(
        path.filename().string(),
        ": the attribute must be a .ply (vertex colours), .obj (UVs) or .csv (values)"));
  }
  absl::StatusOr<std::string> bytes = ReadBytes(path);
  if (!bytes.ok()) return bytes.status();
  absl::StatusOr<AttributeChannel> channel =
      extension == ".ply"   ? ReadPlyColors(path, *bytes)
      : extension == ".obj" ? ReadObjUvs(path, *bytes)
                            : ReadValuesCsv(path, *bytes, vertices, csv_kind);
  if (!channel.ok()) return channel.status();
  if (channel->num_vertices() != vertices) {
    return absl::InvalidArgumentError(
        absl::StrCat(path.filename().string(), ": ", channel->num_vertices(),
                     " vertices, but the source shape has ", vertices));
  }
  if (mesh != nullptr && extension != ".csv") {
    absl::StatusOr<TriangleMesh> loaded = ParseMesh(*bytes, path.filename().string());
    if (!loaded.ok()) return loaded.status();
    *mesh = *std::move(loaded);
  }
  return channel;
}

}  // namespace cmaps::cli
