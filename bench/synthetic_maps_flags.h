// The command-line flags of the bench drivers that make initial maps from ground truth
// (maps/synthetic_initial_maps.h): --pairs knn:K|all, --wrong F, --patch R, --jitter F,
// --flip F, --seed S.
#ifndef CMAPS_BENCH_SYNTHETIC_MAPS_FLAGS_H_
#define CMAPS_BENCH_SYNTHETIC_MAPS_FLAGS_H_

#include <cstdint>
#include <optional>

#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/string_view.h"
#include "cmaps/maps/synthetic_initial_maps.h"

namespace cmaps::bench {

// nullopt when `flag` is not one of the flags above; otherwise whether `value` parsed
// (then stored in `options`).
inline std::optional<bool> ParseSyntheticMapsFlag(absl::string_view flag,
                                                  absl::string_view value,
                                                  SyntheticMapsOptions& options) {
  CorruptionOptions& corruption = options.corruption;
  if (flag == "--pairs") {
    options.pairs.degree = 0;  // all ordered pairs
    return value == "all" || (absl::StartsWith(value, "knn:") &&
                              absl::SimpleAtoi(value.substr(4), &options.pairs.degree));
  }
  if (flag == "--wrong") return absl::SimpleAtod(value, &corruption.wrong_fraction);
  if (flag == "--patch") return absl::SimpleAtoi(value, &corruption.wrong_patch_rings);
  if (flag == "--jitter") return absl::SimpleAtod(value, &corruption.jitter_fraction);
  if (flag == "--flip") return absl::SimpleAtod(value, &corruption.flip_fraction);
  if (flag == "--seed") {
    uint64_t seed = 0;
    const bool ok = absl::SimpleAtoi(value, &seed);
    options.pairs.seed = corruption.seed = seed;
    return ok;
  }
  return std::nullopt;
}

}  // namespace cmaps::bench

#endif  // CMAPS_BENCH_SYNTHETIC_MAPS_FLAGS_H_
