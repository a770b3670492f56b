// Records that several units of a shard read (the shapes and spectra of the pairs that
// initial_maps matches), shared between the threads of the shard. Each is dropped when
// the shard's last unit that needs it is done, and at most `capacity` are held: beyond
// that the least recently used one that no unit holds is dropped and read again when
// needed, so the shard's memory does not grow with n (a shard's edges are sorted by
// source shape, but their targets are any shape).
#ifndef CMAPS_PIPELINE_INTERNAL_SHARED_CACHE_H_
#define CMAPS_PIPELINE_INTERNAL_SHARED_CACHE_H_

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>

#include "absl/status/statusor.h"
#include "cmaps/base/status_macros.h"

namespace cmaps::pipeline_internal {

template <typename T>
class SharedCache {
 public:
  using Load = std::function<absl::StatusOr<T>(int key)>;
  SharedCache(Load load, int capacity) : load_(std::move(load)), capacity_(capacity) {}

  // One more unit will Get and then Release `key`.
  void Expect(int key) {
    std::lock_guard lock(mutex_);
    ++uses_[key];
  }
  absl::StatusOr<std::shared_ptr<const T>> Get(int key) {
    std::lock_guard lock(mutex_);
    auto it = values_.find(key);
    if (it != values_.end()) {
      it->second.last_use = ++clock_;
      return it->second.value;
    }
    ++loads_;
    CMAPS_ASSIGN_OR_RETURN(T value, load_(key));
    auto shared = std::make_shared<const T>(std::move(value));
    values_.emplace(key, Entry{shared, ++clock_});
    Trim();  // `shared` is held here, so it stays
    return shared;
  }
  void Release(int key) {
    std::lock_guard lock(mutex_);
    if (--uses_[key] <= 0) values_.erase(key);
  }
  // How many times a value was loaded (for tests).
  int64_t loads() const {
    std::lock_guard lock(mutex_);
    return loads_;
  }

 private:
  struct Entry {
    std::shared_ptr<const T> value;
    int64_t last_use;
  };
  // Drops the least recently used values that no caller holds while over capacity.
  void Trim() {
    while (static_cast<int>(values_.size()) > capacity_) {
      auto oldest = values_.end();
      for (auto it = values_.begin(); it != values_.end(); ++it) {
        if (it->second.value.use_count() > 1) continue;
        if (oldest == values_.end() || it->second.last_use < oldest->second.last_use) {
          oldest = it;
        }
      }
      if (oldest == values_.end()) return;  // every value is in use
      values_.erase(oldest);
    }
  }

  Load load_;
  int capacity_;
  mutable std::mutex mutex_;
  std::map<int, int> uses_;
  std::map<int, Entry> values_;
  int64_t clock_ = 0, loads_ = 0;
};

}  // namespace cmaps::pipeline_internal

#endif  // CMAPS_PIPELINE_INTERNAL_SHARED_CACHE_H_
