// The server's files under --data-dir:
//   collections/<name>/v<version>.cmaps   one immutable version (a snapshot file,
//                                          docs/SNAPSHOT.md), <version> 8+ digits
//   jobs/<job id>.job                      the record of a build job
// Every file is written atomically (temporary file, fsync, rename, fsync of the
// folder), so a kill -9 at any moment leaves complete files only, plus temporaries
// that Prepare() removes at the next start. The current version of a collection is
// its highest version on disk: committing a new version is the rename of its file.
#ifndef CMAPS_SERVER_COLLECTION_STORE_H_
#define CMAPS_SERVER_COLLECTION_STORE_H_

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "cmaps/store/snapshot_file.h"

namespace cmaps::server {

// `[a-z0-9][a-z0-9_-]{0,63}`: safe as a folder name and in a URL, never a path.
bool IsValidCollectionName(absl::string_view name);
// InvalidArgument naming `field` when the name is not valid.
absl::Status CheckCollectionName(absl::string_view name, absl::string_view field);

class CollectionStore {
 public:
  explicit CollectionStore(std::filesystem::path data_dir)
      : data_dir_(std::move(data_dir)) {}

  // Creates the folders and removes temporaries left by a crash.
  absl::Status Prepare() const;

  // Versions on disk per collection, increasing.
  absl::StatusOr<std::map<std::string, std::vector<uint64_t>>> List() const;

  std::filesystem::path VersionPath(absl::string_view name, uint64_t version) const;
  std::filesystem::path jobs_dir() const { return data_dir_ / "jobs"; }

  absl::Status WriteVersion(absl::string_view name, uint64_t version,
                            const SnapshotFile& snapshot) const;
  absl::Status RemoveVersion(absl::string_view name, uint64_t version) const;
  // Removes the collection's folder once its last version is gone.
  absl::Status RemoveCollectionIfEmpty(absl::string_view name) const;

 private:
  std::filesystem::path collections_dir() const { return data_dir_ / "collections"; }
  std::filesystem::path data_dir_;
};

}  // namespace cmaps::server

#endif  // CMAPS_SERVER_COLLECTION_STORE_H_
