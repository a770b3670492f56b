#include "cmaps/mesh/mesh_io.h"

#include <cstdio>
#include <limits>
#include <string>
#include <system_error>
#include <utility>

#include "absl/strings/ascii.h"
#include "absl/strings/str_cat.h"
#include "cmaps/base/file_error.h"
#include "cmaps/base/input_file.h"
#include "cmaps/base/status_macros.h"
#include "mesh/internal/file_checks.h"
#include "mesh/internal/mesh_builder.h"
#include "mesh/internal/obj_reader.h"
#include "mesh/internal/off_reader.h"
#include "mesh/internal/ply_reader.h"
#include "mesh/internal/stl_reader.h"
#include "mesh/internal/validation.h"

namespace cmaps {
namespace {

using mesh_internal::CheckOptions;
using mesh_internal::CheckSize;
using mesh_internal::InFile;

using ReaderFn = absl::Status (*)(absl::string_view, mesh_internal::MeshBuilder*);

// The reader for a file name's extension (case-insensitive), or null.
ReaderFn ReaderFor(const std::filesystem::path& name) {
  const std::string ext = absl::AsciiStrToLower(name.extension().string());
  if (ext == ".off") return &mesh_internal::ReadOff;
  if (ext == ".ply") return &mesh_internal::ReadPly;
  if (ext == ".obj") return &mesh_internal::ReadObj;
  if (ext == ".stl") return &mesh_internal::ReadStl;
  return nullptr;
}

absl::Status UnknownExtension(const std::string& file) {
  return absl::InvalidArgumentError(absl::StrCat(
      file, ": unknown mesh format (extension must be .off, .ply, .obj or .stl)"));
}

}  // namespace

absl::Status MeshLoadOptions::Validate() const {
  if (max_file_bytes <= 0)
    return absl::InvalidArgumentError("max_file_bytes must be > 0");
  if (max_vertices <= 0) return absl::InvalidArgumentError("max_vertices must be > 0");
  if (max_faces <= 0 || max_faces > std::numeric_limits<int>::max() / 3) {
    return absl::InvalidArgumentError(absl::StrCat(
        "max_faces must be in [1, ", std::numeric_limits<int>::max() / 3, "]"));
  }
  return absl::OkStatus();
}

absl::StatusOr<TriangleMesh> ParseMesh(std::string_view bytes, std::string_view file_name,
                                       const MeshLoadOptions& options,
                                       MeshReport* report) {
  CMAPS_RETURN_IF_ERROR(CheckOptions(options));
  const std::filesystem::path name = std::filesystem::path(file_name).filename();
  const std::string file = name.string();
  const ReaderFn read = ReaderFor(name);
  if (read == nullptr) return UnknownExtension(file);
  CMAPS_RETURN_IF_ERROR(CheckSize(file, bytes.size(), options));

  mesh_internal::MeshBuilder builder(options);
  // Debian's Abseil has its own string_view type.
  if (absl::Status s = read(absl::string_view(bytes.data(), bytes.size()), &builder);
      !s.ok()) {
    return InFile(file, s);
  }
  MeshReport local;
  MeshReport* out = report != nullptr ? report : &local;
  *out = MeshReport();
  out->format = builder.format();
  out->input_faces = builder.num_input_faces();
  out->polygons_triangulated = builder.polygons_triangulated();
  out->stl_corners_merged = builder.merged_corners();
  TriangleMesh mesh = builder.TakeMesh(name.stem().string());
  if (absl::Status s = mesh_internal::ValidateAndCleanInPlace(&mesh, out); !s.ok()) {
    return InFile(file, s);
  }
  return mesh;
}

absl::StatusOr<TriangleMesh> LoadMesh(const std::filesystem::path& path,
                                      const MeshLoadOptions& options,
                                      MeshReport* report) {
  CMAPS_RETURN_IF_ERROR(CheckOptions(options));
  const std::string file = path.filename().string();
  // The extension first: never read a large file cmaps cannot parse anyway.
  if (ReaderFor(path.filename()) == nullptr) return UnknownExtension(file);
  // A FIFO, a device or a folder is refused by the open itself (base/input_file.h).
  absl::StatusOr<InputFile> input = InputFile::Open(path, file);
  if (absl::IsNotFound(input.status())) {
    return absl::NotFoundError(absl::StrCat(file, ": no such file"));
  }
  if (!input.ok()) return input.status();
  CMAPS_RETURN_IF_ERROR(CheckSize(file, input->size(), options));
  CMAPS_ASSIGN_OR_RETURN(const std::string bytes, input->ReadAll(input->size()));
  if (bytes.size() != input->size()) {
    return absl::InvalidArgumentError(absl::StrCat(file, ": read ", bytes.size(), " of ",
                                                   input->size(),
                                                   " bytes (changed while reading?)"));
  }
  return ParseMesh(bytes, path.filename().string(), options, report);
}

}  // namespace cmaps
