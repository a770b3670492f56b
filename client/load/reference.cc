#include "reference.h"

#include "absl/strings/str_format.h"
#include "cmaps/base/progress.h"
#include "cmaps/base/status_macros.h"
#include "cmaps/pipeline/dense_maps.h"
#include "cmaps/pipeline/snapshot_conversion.h"
#include "cmaps/store/snapshot_file.h"

namespace cmaps::load {

VersionReference::VersionReference(BuiltCollection collection)
    : collection_(std::move(collection)) {
  for (int i = 0; i < num_shapes(); ++i) index_.emplace(collection_.shapes[i].name, i);
}

absl::StatusOr<std::unique_ptr<VersionReference>> VersionReference::Load(
    const std::filesystem::path& snapshot) {
  CMAPS_ASSIGN_OR_RETURN(const SnapshotFile file, SnapshotFile::Read(snapshot));
  CMAPS_ASSIGN_OR_RETURN(BuiltCollection collection, FromSnapshot(file));
  if (!collection.maps) {
    return absl::FailedPreconditionError(snapshot.string() + ": no network");
  }
  // A snapshot written without dense-map data gets it here, as the server's load does.
  NullProgress progress;
  CMAPS_RETURN_IF_ERROR(AddDenseData(collection, DenseMapsOptions{}, progress));
  return std::unique_ptr<VersionReference>(new VersionReference(std::move(collection)));
}

int VersionReference::FindShape(const std::string& name) const {
  const auto found = index_.find(name);
  return found == index_.end() ? -1 : found->second;
}

absl::StatusOr<std::shared_ptr<const std::vector<SampleImage>>> VersionReference::Lookups(
    int i, int j) {
  std::lock_guard lock(mutex_);
  auto& slot = lookups_[{i, j}];
  if (slot) return slot;
  auto table = std::make_shared<std::vector<SampleImage>>();
  const Network& network = collection_.maps->network;
  for (int s = 0; s < collection_.shapes[i].num_samples(); ++s) {
    CMAPS_ASSIGN_OR_RETURN(const PointLookup found, network.Lookup(i, s, j, false));
    table->push_back({found.image == kUnmapped ? -1 : found.image, found.distance});
  }
  slot = std::move(table);
  return slot;
}

absl::StatusOr<std::shared_ptr<const SampleRows>> VersionReference::Samples(int i,
                                                                            int j) {
  std::lock_guard lock(mutex_);
  auto& slot = samples_[{i, j}];
  if (slot) return slot;
  const Shape& source = collection_.shapes[i];
  const Shape& target = collection_.shapes[j];
  PointMap map(source.num_samples());
  if (i == j) {
    for (int s = 0; s < source.num_samples(); ++s) map[s] = s;
  } else {
    CMAPS_ASSIGN_OR_RETURN(map, collection_.maps->network.MapSamples(i, j));
  }
  auto rows = std::make_shared<SampleRows>();
  for (int s = 0; s < source.num_samples(); ++s) {
    if (map[s] == kUnmapped) continue;
    rows->source_vertices.push_back(source.samples[s]);
    rows->target_vertices.push_back(target.samples[map[s]]);
  }
  slot = std::move(rows);
  return slot;
}

absl::StatusOr<std::shared_ptr<const std::vector<int>>> VersionReference::Dense(int i,
                                                                                int j) {
  std::lock_guard lock(dense_mutex_);
  auto& slot = dense_[{i, j}];
  if (slot) return slot;
  // As the server does: from the snapshot's per-shape dense data (DENS).
  CMAPS_ASSIGN_OR_RETURN(std::vector<int> map, DenseNetworkMap(collection_, i, j));
  slot = std::make_shared<const std::vector<int>>(std::move(map));
  return slot;
}

absl::StatusOr<QualityReport> VersionReference::Quality() {
  std::lock_guard lock(mutex_);
  if (!quality_) {
    CMAPS_ASSIGN_OR_RETURN(QualityReport report,
                           EvaluateQuality(collection_.maps->network, collection_.shapes,
                                           collection_.sigma));
    quality_ = std::make_unique<QualityReport>(std::move(report));
  }
  return *quality_;
}

std::filesystem::path Reference::SnapshotPath(uint64_t version) const {
  return data_dir_ / "collections" / collection_ /
         absl::StrFormat("v%08d.cmaps", version);
}

absl::StatusOr<VersionReference*> Reference::Get(uint64_t version) {
  std::lock_guard lock(mutex_);
  auto& slot = versions_[version];
  if (!slot) {
    absl::StatusOr<std::unique_ptr<VersionReference>> loaded =
        VersionReference::Load(SnapshotPath(version));
    if (!loaded.ok()) {
      versions_.erase(version);
      return loaded.status();
    }
    slot = *std::move(loaded);
  }
  return slot.get();
}

}  // namespace cmaps::load
