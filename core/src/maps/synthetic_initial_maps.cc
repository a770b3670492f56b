// Ground-truth initial maps with corruption for a benchmark folder (see
// synthetic_initial_maps.h).
#include "cmaps/maps/synthetic_initial_maps.h"

#include <algorithm>
#include <map>
#include <system_error>

#include "absl/strings/ascii.h"
#include "absl/strings/str_cat.h"
#include "cmaps/base/status_macros.h"
#include "cmaps/eval/ground_truth.h"
#include "cmaps/mesh/mesh_io.h"

namespace cmaps {
namespace {

// stem -> path of every mesh file directly inside `dir`.
absl::StatusOr<std::map<std::string, std::filesystem::path>> ListMeshes(
    const std::filesystem::path& dir) {
  std::error_code error;
  std::filesystem::directory_iterator it(dir, error);
  if (error) {
    return absl::NotFoundError(
        absl::StrCat(dir.string(), ": cannot list the folder: ", error.message()));
  }
  std::map<std::string, std::filesystem::path> meshes;
  for (; it != std::filesystem::directory_iterator(); it.increment(error)) {
    if (error) break;
    if (!it->is_regular_file(error)) continue;
    const std::string extension = absl::AsciiStrToLower(it->path().extension().string());
    if (extension != ".off" && extension != ".obj" && extension != ".ply" &&
        extension != ".stl") {
      continue;
    }
    const std::string stem = it->path().stem().string();
    if (!meshes.emplace(stem, it->path()).second) {
      return absl::InvalidArgumentError(absl::StrCat(dir.string(), ": two meshes named '",
                                                     stem, "' (", meshes[stem].string(),
                                                     ", ", it->path().string(), ")"));
    }
  }
  if (error) {
    return absl::InternalError(
        absl::StrCat(dir.string(), ": listing failed: ", error.message()));
  }
  return meshes;
}

}  // namespace

absl::Status SyntheticMapsOptions::Validate() const {
  CMAPS_RETURN_IF_ERROR(pairs.Validate());
  return corruption.Validate();
}

absl::StatusOr<SyntheticMaps> MakeSyntheticInitialMaps(
    const std::filesystem::path& collection_dir, const SyntheticMapsOptions& options) {
  CMAPS_RETURN_IF_ERROR(options.Validate());
  absl::StatusOr<std::map<std::string, std::filesystem::path>> files =
      ListMeshes(collection_dir);
  if (!files.ok()) return files.status();

  SyntheticMaps result;
  if (options.shapes.empty()) {
    for (const auto& [stem, path] : *files) result.shape_names.push_back(stem);
  } else {
    result.shape_names = options.shapes;
    std::vector<std::string> sorted = options.shapes;
    std::sort(sorted.begin(), sorted.end());
    if (auto dup = std::adjacent_find(sorted.begin(), sorted.end());
        dup != sorted.end()) {
      return absl::InvalidArgumentError(absl::StrCat("shape '", *dup, "' given twice"));
    }
  }
  const int n = static_cast<int>(result.shape_names.size());
  if (n < 2) {
    return absl::InvalidArgumentError(
        absl::StrCat(collection_dir.string(), ": need at least 2 shapes, have ", n));
  }

  GroundTruthSource source = options.ground_truth;
  if (source == GroundTruthSource::kAuto) {
    std::error_code error;
    source = std::filesystem::is_directory(collection_dir / "corres", error)
                 ? GroundTruthSource::kTemplate
                 : GroundTruthSource::kIdentity;
  }

  std::vector<TriangleMesh> meshes;
  std::vector<ShapeGroundTruth> truth;
  meshes.reserve(n);
  truth.reserve(n);
  for (const std::string& name : result.shape_names) {
    auto it = files->find(name);
    if (it == files->end()) {
      return absl::NotFoundError(
          absl::StrCat(collection_dir.string(), ": no mesh named '", name, "'"));
    }
    absl::StatusOr<TriangleMesh> mesh = LoadMesh(it->second);
    if (!mesh.ok()) return mesh.status();
    if (source == GroundTruthSource::kTemplate) {
      absl::StatusOr<ShapeGroundTruth> shape_truth =
          ReadTemplateGroundTruth(collection_dir, name, mesh->num_vertices());
      if (!shape_truth.ok()) return shape_truth.status();
      truth.push_back(*std::move(shape_truth));
    } else {
      if (!meshes.empty() && mesh->num_vertices() != meshes.front().num_vertices()) {
        return absl::InvalidArgumentError(absl::StrCat(
            "identity ground truth needs equal vertex counts: '", name, "' has ",
            mesh->num_vertices(), ", '", result.shape_names.front(), "' has ",
            meshes.front().num_vertices()));
      }
      truth.push_back(IdentityGroundTruth(mesh->num_vertices()));
    }
    meshes.push_back(*std::move(mesh));
  }

  absl::StatusOr<std::vector<std::pair<int, int>>> pairs = SelectPairs(n, options.pairs);
  if (!pairs.ok()) return pairs.status();
  absl::StatusOr<std::vector<VertexMap>> maps =
      MakeCorruptedMaps(meshes, truth, *pairs, options.corruption, &result.summary);
  if (!maps.ok()) return maps.status();
  result.maps = *std::move(maps);
  return result;
}

}  // namespace cmaps
