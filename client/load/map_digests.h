// Whole maps received (GetMap at either level, and the map a transfer implies) are
// kept as digests and checked against the reference once the load has ended, so that
// the client computes no dense map while it measures. A mismatch counts as an error of
// the scenario that received the map.
#ifndef CMAPS_CLIENT_LOAD_MAP_DIGESTS_H_
#define CMAPS_CLIENT_LOAD_MAP_DIGESTS_H_

#include <cstdint>
#include <map>
#include <mutex>
#include <span>
#include <tuple>

#include "reference.h"
#include "scenario_stats.h"

namespace cmaps::load {

// FNV-1a over 32-bit values, fed in pieces (a map's chunks).
class RowDigest {
 public:
  void Add(std::span<const int> values);
  uint64_t value() const { return hash_; }

 private:
  uint64_t hash_ = 14695981039346656037ULL;
};

// The digest of a map: its source rows (empty at the vertex level) and target rows.
uint64_t MapDigest(const RowDigest& sources, const RowDigest& targets);

enum class MapLevelKind { kSamples, kVertices };

class MapDigests {
 public:
  void Add(ScenarioStats* stats, MapLevelKind level, uint64_t version, int i, int j,
           uint64_t digest);
  // Checks every digest added; returns the number of maps checked.
  int64_t Check(Reference& reference);

 private:
  using Key = std::tuple<ScenarioStats*, MapLevelKind, uint64_t, int, int, uint64_t>;
  std::mutex mutex_;
  std::map<Key, int64_t> counts_;
};

}  // namespace cmaps::load

#endif  // CMAPS_CLIENT_LOAD_MAP_DIGESTS_H_
