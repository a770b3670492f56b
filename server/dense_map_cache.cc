#include "dense_map_cache.h"

namespace cmaps::server {
namespace {

int64_t BytesOf(const DenseMap& map) {
  return static_cast<int64_t>(map->size() * sizeof(int)) + 64;
}

}  // namespace

absl::StatusOr<DenseMap> DenseMapCache::GetOrCompute(
    const Key& key, const std::function<absl::StatusOr<std::vector<int>>()>& compute) {
  std::promise<absl::StatusOr<DenseMap>> promise;
  {
    std::unique_lock lock(mutex_);
    if (const auto found = entries_.find(key); found != entries_.end()) {
      lru_.splice(lru_.begin(), lru_, found->second);
      ++hits_;
      return found->second->second;
    }
    if (const auto running = in_flight_.find(key); running != in_flight_.end()) {
      Shared shared = running->second;
      lock.unlock();
      return shared.get();
    }
    ++misses_;
    in_flight_.emplace(key, promise.get_future().share());
  }
  absl::StatusOr<std::vector<int>> computed = compute();
  absl::StatusOr<DenseMap> result =
      computed.ok() ? absl::StatusOr<DenseMap>(
                          std::make_shared<const std::vector<int>>(*std::move(computed)))
                    : absl::StatusOr<DenseMap>(computed.status());
  {
    std::lock_guard lock(mutex_);
    in_flight_.erase(key);
    if (result.ok()) Insert(key, *result);
  }
  promise.set_value(result);
  return result;
}

void DenseMapCache::Insert(const Key& key, DenseMap map) {
  const int64_t bytes = BytesOf(map);
  if (bytes > max_bytes_) return;  // larger than the whole cache: serve, do not keep
  lru_.emplace_front(key, std::move(map));
  entries_[key] = lru_.begin();
  bytes_ += bytes;
  while (bytes_ > max_bytes_) {
    bytes_ -= BytesOf(lru_.back().second);
    entries_.erase(lru_.back().first);
    lru_.pop_back();
  }
}

int64_t DenseMapCache::bytes() const {
  std::lock_guard lock(mutex_);
  return bytes_;
}
int64_t DenseMapCache::hits() const {
  std::lock_guard lock(mutex_);
  return hits_;
}
int64_t DenseMapCache::misses() const {
  std::lock_guard lock(mutex_);
  return misses_;
}

}  // namespace cmaps::server
