// The command-line flags of the bench drivers that make initial maps from ground truth
// (maps/synthetic_initial_maps.h): --pairs knn:K|all, --wrong F, --patch R, --jitter F,
// --flip F, --seed S.
#ifndef CMAPS_BENCH_SYNTHETIC_MAPS_FLAGS_H_
#define CMAPS_BENCH_SYNTHETIC_MAPS_FLAGS_H_

#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "bench_flags.h"
#include "cmaps/maps/synthetic_initial_maps.h"
#include "command_line.h"

namespace cmaps::bench {

inline std::vector<cli::FlagSpec> SyntheticMapsFlagSpecs() {
  return {{"pairs", true},  {"wrong", true}, {"patch", true},
          {"jitter", true}, {"flip", true},  {"seed", true}};
}

// Stores the flags above that are given in `options`; false (after printing why to
// stderr) when one does not parse.
inline bool ReadSyntheticMapsFlags(const char* program, const cli::ParsedFlags& flags,
                                   SyntheticMapsOptions& options) {
  CorruptionOptions& corruption = options.corruption;
  if (const std::optional<std::string> pairs = flags.Get("pairs")) {
    const std::optional<int> degree = ParseGraphDegree(*pairs);
    if (!degree) {
      std::fprintf(stderr, "%s: --pairs must be all or knn:K (K >= 1), got '%s'\n",
                   program, pairs->c_str());
      return false;
    }
    options.pairs.degree = *degree;
  }
  if (flags.Get("seed")) {  // one seed for both the pairs and the corruption
    if (!ReadSeed(program, flags, &options.pairs.seed)) return false;
    corruption.seed = options.pairs.seed;
  }
  constexpr int kMaxInt = std::numeric_limits<int>::max();
  return ReadDouble(program, flags, "wrong", 0.0, 1.0, &corruption.wrong_fraction) &&
         ReadInt(program, flags, "patch", 0, kMaxInt, &corruption.wrong_patch_rings) &&
         ReadDouble(program, flags, "jitter", 0.0, 1.0, &corruption.jitter_fraction) &&
         ReadDouble(program, flags, "flip", 0.0, 1.0, &corruption.flip_fraction);
}

}  // namespace cmaps::bench

#endif  // CMAPS_BENCH_SYNTHETIC_MAPS_FLAGS_H_
