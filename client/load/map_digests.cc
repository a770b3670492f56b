#include "map_digests.h"

#include "absl/strings/str_cat.h"

namespace cmaps::load {
namespace {

absl::StatusOr<uint64_t> ExpectedDigest(VersionReference& version, MapLevelKind level,
                                        int i, int j) {
  RowDigest sources, targets;
  if (level == MapLevelKind::kSamples) {
    absl::StatusOr<std::shared_ptr<const SampleRows>> rows = version.Samples(i, j);
    if (!rows.ok()) return rows.status();
    sources.Add((*rows)->source_vertices);
    targets.Add((*rows)->target_vertices);
  } else {
    absl::StatusOr<std::shared_ptr<const std::vector<int>>> dense = version.Dense(i, j);
    if (!dense.ok()) return dense.status();
    targets.Add(**dense);
  }
  return MapDigest(sources, targets);
}

}  // namespace

void RowDigest::Add(std::span<const int> values) {
  for (const int value : values) {
    hash_ ^= static_cast<uint32_t>(value);
    hash_ *= 1099511628211ULL;
  }
}

uint64_t MapDigest(const RowDigest& sources, const RowDigest& targets) {
  return sources.value() * 31 + targets.value();
}

void MapDigests::Add(ScenarioStats* stats, MapLevelKind level, uint64_t version, int i,
                     int j, uint64_t digest) {
  std::lock_guard lock(mutex_);
  ++counts_[{stats, level, version, i, j, digest}];
}

int64_t MapDigests::Check(Reference& reference) {
  std::lock_guard lock(mutex_);
  int64_t checked = 0;
  for (const auto& [key, count] : counts_) {
    const auto& [stats, level, version, i, j, digest] = key;
    checked += count;
    absl::StatusOr<VersionReference*> found = reference.Get(version);
    absl::StatusOr<uint64_t> expected =
        found.ok() ? ExpectedDigest(**found, level, i, j) : found.status();
    if (!expected.ok()) {
      for (int64_t k = 0; k < count; ++k) {
        stats->Error(absl::StrCat("no reference for version ", version, ": ",
                                  expected.status().message()));
      }
    } else if (*expected != digest) {
      for (int64_t k = 0; k < count; ++k) {
        stats->Error(
            absl::StrCat("map ", i, " -> ", j, " of version ", version,
                         level == MapLevelKind::kSamples ? " (samples)" : " (vertices)",
                         " differs from the library's"));
      }
    }
  }
  counts_.clear();
  return checked;
}

}  // namespace cmaps::load
