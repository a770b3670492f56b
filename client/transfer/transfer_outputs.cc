#include "transfer/transfer_outputs.h"

#include <cctype>
#include <cstdio>

#include "absl/strings/str_cat.h"
#include "transfer/attribute_colors.h"
#include "transfer/attribute_readers.h"
#include "transfer/attribute_writers.h"
#include "transfer/picture.h"

namespace cmaps::cli {
namespace {

absl::Status CheckMesh(const TriangleMesh* mesh, const AttributeChannel& channel,
                       const std::string& name) {
  if (mesh == nullptr || mesh->num_vertices() == channel.num_vertices())
    return absl::OkStatus();
  return absl::InvalidArgumentError(
      absl::StrCat("the mesh of ", name, " has ", mesh->num_vertices(),
                   " vertices, but the shape has ", channel.num_vertices()));
}

std::string Lower(const std::filesystem::path& path) {
  std::string extension = path.extension().string();
  for (char& c : extension) c = static_cast<char>(std::tolower(c));
  return extension;
}

}  // namespace

absl::Status CheckOutputPaths(const TransferOutputs& outputs) {
  const std::string out = Lower(outputs.out);
  if (out != ".csv" && out != ".ply" && out != ".obj") {
    return absl::InvalidArgumentError(
        absl::StrCat("--out ", outputs.out.string(), ": must end in .ply, .obj or .csv"));
  }
  if (outputs.picture) {
    const std::string picture = Lower(*outputs.picture);
    if (picture != ".svg" && picture != ".png") {
      return absl::InvalidArgumentError(absl::StrCat(
          "--picture ", outputs.picture->string(), ": must end in .svg or .png"));
    }
  }
  return absl::OkStatus();
}

absl::Status WriteTransferOutputs(const TransferOutputs& outputs,
                                  const AttributeChannel& source,
                                  const AttributeChannel& target) {
  if (absl::Status s = CheckMesh(outputs.source_mesh, source, outputs.source_name);
      !s.ok())
    return s;
  if (absl::Status s = CheckMesh(outputs.target_mesh, target, outputs.target_name);
      !s.ok())
    return s;
  if (outputs.picture &&
      (outputs.source_mesh == nullptr || outputs.target_mesh == nullptr)) {
    return absl::FailedPreconditionError(
        "--picture needs the meshes of both shapes (--source-mesh, --target-mesh)");
  }
  const ColorScale scale = ScaleOf(source);
  const std::vector<Rgb> target_colors = AttributeColors(target, scale);
  if (absl::Status s = WriteTransferredAttribute(outputs.out, outputs.target_mesh, target,
                                                 target_colors);
      !s.ok())
    return s;
  std::printf("wrote %s (%s '%s' on %lld vertices of %s)\n", outputs.out.c_str(),
              std::string(AttributeKindName(target.kind)).c_str(), target.name.c_str(),
              static_cast<long long>(target.num_vertices()), outputs.target_name.c_str());
  if (!outputs.picture) return absl::OkStatus();
  const PicturePanel panels[2] = {{outputs.source_mesh, AttributeColors(source, scale),
                                   absl::StrCat(outputs.source_name, " (source)")},
                                  {outputs.target_mesh, target_colors,
                                   absl::StrCat(outputs.target_name, " (target)")}};
  if (absl::Status s = WritePicture(*outputs.picture, panels); !s.ok()) return s;
  std::printf("wrote %s\n", outputs.picture->c_str());
  return absl::OkStatus();
}

}  // namespace cmaps::cli
