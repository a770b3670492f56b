// Dense vertex maps phi_ij kept for reuse, bounded in bytes (least recently used out
// first). The first request of a pair computes the map; requests of the same pair that
// arrive meanwhile wait for that computation instead of repeating it.
#ifndef CMAPS_SERVER_DENSE_MAP_CACHE_H_
#define CMAPS_SERVER_DENSE_MAP_CACHE_H_

#include <cstdint>
#include <functional>
#include <future>
#include <list>
#include <memory>
#include <mutex>
#include <tuple>
#include <vector>

#include "absl/container/flat_hash_map.h"
#include "absl/status/statusor.h"

namespace cmaps::server {

using DenseMap = std::shared_ptr<const std::vector<int>>;

class DenseMapCache {
 public:
  struct Key {
    uint64_t version_serial;  // LoadedVersion::serial()
    int source;
    int target;
    bool operator==(const Key&) const = default;
    template <typename H>
    friend H AbslHashValue(H h, const Key& key) {
      return H::combine(std::move(h), key.version_serial, key.source, key.target);
    }
  };

  explicit DenseMapCache(int64_t max_bytes) : max_bytes_(max_bytes) {}

  // The cached map, or the result of `compute` (run on the calling thread, which may
  // block: call from the worker pool). Errors are not cached.
  absl::StatusOr<DenseMap> GetOrCompute(
      const Key& key, const std::function<absl::StatusOr<std::vector<int>>()>& compute);

  int64_t bytes() const;
  int64_t hits() const;
  int64_t misses() const;

 private:
  using Shared = std::shared_future<absl::StatusOr<DenseMap>>;
  void Insert(const Key& key, DenseMap map);  // mutex_ held

  const int64_t max_bytes_;
  mutable std::mutex mutex_;
  std::list<std::pair<Key, DenseMap>> lru_;  // most recent first
  absl::flat_hash_map<Key, std::list<std::pair<Key, DenseMap>>::iterator> entries_;
  absl::flat_hash_map<Key, Shared> in_flight_;
  int64_t bytes_ = 0;
  int64_t hits_ = 0;
  int64_t misses_ = 0;
};

}  // namespace cmaps::server

#endif  // CMAPS_SERVER_DENSE_MAP_CACHE_H_
