#include "loaded_version.h"

#include <atomic>

#include "absl/strings/str_cat.h"
#include "absl/strings/string_view.h"
#include "cmaps/base/status_macros.h"
#include "cmaps/store/snapshot_file.h"

namespace cmaps::server {
namespace {

std::atomic<uint64_t> next_serial{1};

}  // namespace

LoadedVersion::LoadedVersion(std::string name, uint64_t version,
                             BuiltCollection collection, uint64_t snapshot_bytes)
    : name_(std::move(name)),
      version_(version),
      serial_(next_serial++),
      snapshot_bytes_(snapshot_bytes),
      collection_(std::move(collection)) {
  for (size_t i = 0; i < collection_.shapes.size(); ++i) {
    shape_index_.emplace(collection_.shapes[i].name, static_cast<int>(i));
  }
}

absl::StatusOr<std::shared_ptr<const LoadedVersion>> LoadedVersion::Load(
    std::string name, uint64_t version, const std::filesystem::path& path) {
  CMAPS_ASSIGN_OR_RETURN(const SnapshotFile file, SnapshotFile::Read(path));
  absl::StatusOr<BuiltCollection> collection = FromSnapshot(file);
  if (!collection.ok()) {
    return absl::Status(collection.status().code(),
                        absl::StrCat(path.string(), ": ", collection.status().message()));
  }
  std::error_code error;
  const uint64_t bytes = std::filesystem::file_size(path, error);
  return FromBuilt(std::move(name), version, *std::move(collection), error ? 0 : bytes);
}

absl::StatusOr<std::shared_ptr<const LoadedVersion>> LoadedVersion::FromBuilt(
    std::string name, uint64_t version, BuiltCollection collection,
    uint64_t snapshot_bytes) {
  if (!collection.maps) {
    return absl::FailedPreconditionError(
        absl::StrCat("version ", version, " of ", name, " holds no network"));
  }
  NullProgress progress;
  if (absl::Status status = AddDenseData(collection, DenseMapsOptions{}, progress);
      !status.ok()) {
    return status;
  }
  return std::shared_ptr<const LoadedVersion>(
      new LoadedVersion(std::move(name), version, std::move(collection), snapshot_bytes));
}

absl::StatusOr<int> LoadedVersion::FindShape(absl::string_view name,
                                             absl::string_view field) const {
  const auto found = shape_index_.find(name);
  if (found != shape_index_.end()) return found->second;
  return absl::NotFoundError(absl::StrCat(field, ": no shape '", name.substr(0, 80),
                                          "' in ", name_, " version ", version_));
}

absl::StatusOr<QualityReport> LoadedVersion::Quality() const {
  std::call_once(quality_once_, [this] {
    quality_ = EvaluateQuality(network(), collection_.shapes, collection_.sigma);
  });
  return quality_;
}

absl::StatusOr<std::vector<int>> LoadedVersion::ComputeDenseMap(int i, int j) const {
  return DenseNetworkMap(collection_, i, j);
}

}  // namespace cmaps::server
