// The versions the server serves, in memory. Readers take the whole state with one
// atomic load of a std::shared_ptr<const State> and never lock; a change (a new
// version, a deletion) copies the small map of names, edits the copy under a writer
// mutex and publishes it with one atomic store. A reader that holds a version keeps
// it alive until it lets go, so a swap never fails or changes a running stream.
#ifndef CMAPS_SERVER_COLLECTION_REGISTRY_H_
#define CMAPS_SERVER_COLLECTION_REGISTRY_H_

#include <atomic>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "cmaps/v1/common.pb.h"
#include "loaded_version.h"

namespace cmaps::server {

using VersionPtr = std::shared_ptr<const LoadedVersion>;

class CollectionRegistry {
 public:
  // Per collection, its loaded versions by number; the current one is the last.
  using Versions = std::map<uint64_t, VersionPtr>;
  using State = std::map<std::string, Versions, std::less<>>;

  CollectionRegistry() : state_(std::make_shared<const State>()) {}

  std::shared_ptr<const State> state() const { return state_.load(); }

  // Until then (the versions on disk are being loaded), Resolve answers UNAVAILABLE.
  void SetReady() { ready_ = true; }
  bool ready() const { return ready_; }

  // The version a request names: INVALID_ARGUMENT (bad name), NOT_FOUND (no such
  // collection), FAILED_PRECONDITION (a pinned version that is gone) or UNAVAILABLE
  // (still loading).
  absl::StatusOr<VersionPtr> Resolve(const v1::CollectionRef& ref) const;

  // Adds `version`, which becomes current when it is the highest; keeps the newest
  // `keep` versions and returns the numbers it dropped.
  std::vector<uint64_t> Publish(VersionPtr version, int keep);
  // Removes one version (number > 0) or the whole collection (0); returns the numbers
  // removed (empty when there was nothing to remove).
  std::vector<uint64_t> Remove(const std::string& name, uint64_t version);

 private:
  std::atomic<std::shared_ptr<const State>> state_;
  std::atomic<bool> ready_{false};
  std::mutex writer_;
};

}  // namespace cmaps::server

#endif  // CMAPS_SERVER_COLLECTION_REGISTRY_H_
