// One immutable version of a collection, as the server holds it in memory: the built
// collection read from its snapshot, a name -> shape index table, and what queries
// compute once and keep (the Table 1 statistics). Dense maps come from the per-shape
// data that the build stores in the snapshot (pipeline/dense_maps.h); a snapshot
// written without it gets it computed once, at load.
// Queries share it as std::shared_ptr<const LoadedVersion>: a stream keeps the version
// it started with alive, whatever is swapped in meanwhile.
#ifndef CMAPS_SERVER_LOADED_VERSION_H_
#define CMAPS_SERVER_LOADED_VERSION_H_

#include <cstdint>
#include <filesystem>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <vector>

#include "absl/container/flat_hash_map.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "cmaps/network/quality.h"
#include "cmaps/pipeline/build_pipeline.h"
#include "cmaps/pipeline/dense_maps.h"

namespace cmaps::server {

class LoadedVersion {
 public:
  // Reads and checks the snapshot at `path`; it must hold a network.
  static absl::StatusOr<std::shared_ptr<const LoadedVersion>> Load(
      std::string name, uint64_t version, const std::filesystem::path& path);
  // A version from a build that has just been written (`snapshot_bytes` on disk).
  static absl::StatusOr<std::shared_ptr<const LoadedVersion>> FromBuilt(
      std::string name, uint64_t version, BuiltCollection collection,
      uint64_t snapshot_bytes);

  const std::string& name() const { return name_; }
  uint64_t version() const { return version_; }
  // Unique in the process (versions of deleted and rebuilt collections included): the
  // key of caches.
  uint64_t serial() const { return serial_; }
  uint64_t snapshot_bytes() const { return snapshot_bytes_; }
  const BuiltCollection& collection() const { return collection_; }
  const Network& network() const { return collection_.maps->network; }
  int num_shapes() const { return static_cast<int>(collection_.shapes.size()); }
  const Shape& shape(int i) const { return collection_.shapes[i]; }

  // The shape's index, or NotFound naming `field`.
  absl::StatusOr<int> FindShape(absl::string_view name, absl::string_view field) const;

  // Table 1 statistics, computed at the first call (tens of ms at 20 shapes).
  absl::StatusOr<QualityReport> Quality() const;

  // phi_ij made dense (pipeline/dense_maps.h) from the stored per-shape data.
  // Thread-safe; a tenth of a second at 5k vertices: call it from the pool.
  absl::StatusOr<std::vector<int>> ComputeDenseMap(int i, int j) const;

 private:
  LoadedVersion(std::string name, uint64_t version, BuiltCollection collection,
                uint64_t snapshot_bytes);

  std::string name_;
  uint64_t version_;
  uint64_t serial_;
  uint64_t snapshot_bytes_;
  BuiltCollection collection_;
  absl::flat_hash_map<std::string, int> shape_index_;

  mutable std::once_flag quality_once_;
  mutable absl::StatusOr<QualityReport> quality_;
};

}  // namespace cmaps::server

#endif  // CMAPS_SERVER_LOADED_VERSION_H_
