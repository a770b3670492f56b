// What the server should answer, computed by the library from the same snapshot file
// the server serves (<data-dir>/collections/<name>/v<8 digits>.cmaps, read with
// SnapshotFile::Read + FromSnapshot): lookups, sample maps, dense maps and Table 1
// statistics, each computed once per version at its first use. Thread-safe.
#ifndef CMAPS_CLIENT_LOAD_REFERENCE_H_
#define CMAPS_CLIENT_LOAD_REFERENCE_H_

#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include "absl/container/flat_hash_map.h"
#include "absl/status/statusor.h"
#include "cmaps/network/quality.h"
#include "cmaps/pipeline/build_pipeline.h"

namespace cmaps::load {

// One sample's answer toward a target shape.
struct SampleImage {
  int image = -1;  // target sample, -1 when unmapped
  double distance = 0;
};

// The rows of GetMap at the sample level.
struct SampleRows {
  std::vector<int> source_vertices, target_vertices;
};

class VersionReference {
 public:
  static absl::StatusOr<std::unique_ptr<VersionReference>> Load(
      const std::filesystem::path& snapshot);

  const BuiltCollection& collection() const { return collection_; }
  int num_shapes() const { return static_cast<int>(collection_.shapes.size()); }
  int FindShape(const std::string& name) const;  // -1 when absent

  // Every sample of shape i looked up toward j (Network::Lookup, no route).
  absl::StatusOr<std::shared_ptr<const std::vector<SampleImage>>> Lookups(int i, int j);
  absl::StatusOr<std::shared_ptr<const SampleRows>> Samples(int i, int j);
  // phi_ij made dense as the server makes it (DenseNetworkMap on the snapshot's data).
  absl::StatusOr<std::shared_ptr<const std::vector<int>>> Dense(int i, int j);
  absl::StatusOr<QualityReport> Quality();

 private:
  explicit VersionReference(BuiltCollection collection);

  BuiltCollection collection_;
  absl::flat_hash_map<std::string, int> index_;
  std::mutex mutex_;        // guards lookups_, samples_ and quality_
  std::mutex dense_mutex_;  // guards dense_ (slow: held while a map is computed)
  std::map<std::pair<int, int>, std::shared_ptr<const std::vector<SampleImage>>> lookups_;
  std::map<std::pair<int, int>, std::shared_ptr<const SampleRows>> samples_;
  std::map<std::pair<int, int>, std::shared_ptr<const std::vector<int>>> dense_;
  std::unique_ptr<QualityReport> quality_;
};

class Reference {
 public:
  Reference(std::filesystem::path data_dir, std::string collection)
      : data_dir_(std::move(data_dir)), collection_(std::move(collection)) {}

  // The snapshot path of `version`.
  std::filesystem::path SnapshotPath(uint64_t version) const;
  // The version's reference, loaded at the first call.
  absl::StatusOr<VersionReference*> Get(uint64_t version);

 private:
  const std::filesystem::path data_dir_;
  const std::string collection_;
  std::mutex mutex_;
  std::map<uint64_t, std::unique_ptr<VersionReference>> versions_;
};

}  // namespace cmaps::load

#endif  // CMAPS_CLIENT_LOAD_REFERENCE_H_
