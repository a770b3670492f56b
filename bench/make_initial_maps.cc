// cmaps-make-initial-maps: writes initial maps for experiments as CSV (the format of
// cmaps/maps/initial_map_csv.h), from a benchmark folder's ground truth with seeded,
// controlled corruption (cmaps/maps/corruption.h). Example:
//
//   cmaps-make-initial-maps --collection ../shared/data/faust5k --shapes all
//       --pairs knn:4 --wrong 0.3 --jitter 0.1 --flip 0.2 --seed 1 --out maps.csv
#include <cstdint>
#include <cstdio>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_split.h"
#include "absl/strings/string_view.h"
#include "bench_flags.h"
#include "cmaps/base/status_macros.h"
#include "cmaps/maps/initial_map_csv.h"
#include "cmaps/maps/synthetic_initial_maps.h"
#include "command_line.h"

namespace {

constexpr char kUsage[] =
    "usage: cmaps-make-initial-maps --collection DIR --out FILE.csv [options]\n"
    "  --shapes a,b,c|all    shapes (file stems) in this order; default all\n"
    "  --pairs all|knn:K     all ordered pairs (default), or a seeded random connected\n"
    "                        graph where every shape has >= K neighbours (both\n"
    "                        directions mapped, valence about K)\n"
    "  --wrong F             fraction of rows per map with a random wrong target (0)\n"
    "  --wrong-patch-rings R 0: wrong rows independent (most are outvoted when rows\n"
    "                        are snapped to samples); R > 0: wrong rows in patches of\n"
    "                        radius R edge steps sent onto one wrong region (0)\n"
    "  --jitter F            fraction of rows moved within --jitter-rings (0)\n"
    "  --jitter-rings R      jitter radius in mesh edge steps (2)\n"
    "  --flip F              fraction of maps using the mirrored ground truth (0)\n"
    "  --weight W            weight of every map (1)\n"
    "  --seed S              std::mt19937_64 seed (1)\n"
    "  --gt auto|template|identity  ground truth: corres/<name>.vts or vertex k <-> k\n"
    "                        (auto: template when DIR/corres exists)\n";

int Usage(const std::string& message) {
  std::fprintf(stderr, "cmaps-make-initial-maps: %s\n%s", message.c_str(), kUsage);
  return 2;
}

absl::Status Bad(const std::string& flag, const std::string& value) {
  return absl::InvalidArgumentError("bad value '" + value + "' for --" + flag);
}

absl::Status ReadShapes(const cmaps::cli::ParsedFlags& flags,
                        cmaps::SyntheticMapsOptions& options) {
  const std::optional<std::string> value = flags.Get("shapes");
  if (!value) return absl::OkStatus();
  options.shapes.clear();
  if (*value == "all") return absl::OkStatus();
  for (absl::string_view name : absl::StrSplit(*value, ',', absl::SkipEmpty())) {
    options.shapes.emplace_back(name);
  }
  return options.shapes.empty() ? Bad("shapes", *value) : absl::OkStatus();
}

absl::Status ReadPairs(const cmaps::cli::ParsedFlags& flags,
                       cmaps::SyntheticMapsOptions& options) {
  const std::optional<std::string> value = flags.Get("pairs");
  if (!value) return absl::OkStatus();
  const std::optional<int> degree = cmaps::bench::ParseGraphDegree(*value);
  if (!degree) return Bad("pairs", *value);
  options.pairs.degree = *degree;
  return absl::OkStatus();
}

// A number flag parsed with absl::SimpleAtod / SimpleAtoi into `*out` when given.
template <typename T>
absl::Status ReadNumber(const cmaps::cli::ParsedFlags& flags, const std::string& flag,
                        T* out) {
  const std::optional<std::string> value = flags.Get(flag);
  if (!value) return absl::OkStatus();
  bool ok;
  if constexpr (std::is_floating_point_v<T>) {
    ok = absl::SimpleAtod(*value, out);
  } else {
    ok = absl::SimpleAtoi(*value, out);
  }
  return ok ? absl::OkStatus() : Bad(flag, *value);
}

absl::Status ReadGroundTruth(const cmaps::cli::ParsedFlags& flags,
                             cmaps::SyntheticMapsOptions& options) {
  const std::optional<std::string> value = flags.Get("gt");
  if (!value) return absl::OkStatus();
  if (*value == "auto") {
    options.ground_truth = cmaps::GroundTruthSource::kAuto;
  } else if (*value == "template") {
    options.ground_truth = cmaps::GroundTruthSource::kTemplate;
  } else if (*value == "identity") {
    options.ground_truth = cmaps::GroundTruthSource::kIdentity;
  } else {
    return Bad("gt", *value);
  }
  return absl::OkStatus();
}

absl::Status ReadOptions(const cmaps::cli::ParsedFlags& flags,
                         cmaps::SyntheticMapsOptions& options) {
  cmaps::CorruptionOptions& corruption = options.corruption;
  CMAPS_RETURN_IF_ERROR(ReadShapes(flags, options));
  CMAPS_RETURN_IF_ERROR(ReadPairs(flags, options));
  CMAPS_RETURN_IF_ERROR(ReadNumber(flags, "wrong", &corruption.wrong_fraction));
  CMAPS_RETURN_IF_ERROR(
      ReadNumber(flags, "wrong-patch-rings", &corruption.wrong_patch_rings));
  CMAPS_RETURN_IF_ERROR(ReadNumber(flags, "jitter", &corruption.jitter_fraction));
  CMAPS_RETURN_IF_ERROR(ReadNumber(flags, "jitter-rings", &corruption.jitter_rings));
  CMAPS_RETURN_IF_ERROR(ReadNumber(flags, "flip", &corruption.flip_fraction));
  CMAPS_RETURN_IF_ERROR(ReadNumber(flags, "weight", &corruption.weight));
  uint64_t seed = options.pairs.seed;
  CMAPS_RETURN_IF_ERROR(ReadNumber(flags, "seed", &seed));
  if (flags.Has("seed")) options.pairs.seed = corruption.seed = seed;
  return ReadGroundTruth(flags, options);
}

}  // namespace

int main(int argc, char** argv) {
  std::string collection, out;
  cmaps::SyntheticMapsOptions options;
  if (argc == 2 && std::string(argv[1]) == "-h") {
    std::fputs(kUsage, stdout);
    return 0;
  }
  absl::StatusOr<cmaps::cli::ParsedFlags> parsed = cmaps::cli::ParseFlags(
      std::vector<std::string>(argv + 1, argv + argc), {{"help", false},
                                                        {"collection", true},
                                                        {"out", true},
                                                        {"shapes", true},
                                                        {"pairs", true},
                                                        {"wrong", true},
                                                        {"wrong-patch-rings", true},
                                                        {"jitter", true},
                                                        {"jitter-rings", true},
                                                        {"flip", true},
                                                        {"weight", true},
                                                        {"seed", true},
                                                        {"gt", true}});
  if (!parsed.ok()) return Usage(std::string(parsed.status().message()));
  const cmaps::cli::ParsedFlags& flags = *parsed;
  if (flags.Has("help")) {
    std::fputs(kUsage, stdout);
    return 0;
  }
  collection = flags.Get("collection").value_or("");
  out = flags.Get("out").value_or("");
  if (absl::Status status = ReadOptions(flags, options); !status.ok()) {
    return Usage(std::string(status.message()));
  }
  if (collection.empty()) return Usage("--collection is required");
  if (out.empty()) return Usage("--out is required");
  if (absl::Status status = options.Validate(); !status.ok()) {
    return Usage(std::string(status.message()));
  }

  const absl::StatusOr<cmaps::SyntheticMaps> maps =
      cmaps::MakeSyntheticInitialMaps(collection, options);
  if (!maps.ok()) {
    std::fprintf(stderr, "cmaps-make-initial-maps: %s\n",
                 maps.status().ToString().c_str());
    return 1;
  }
  if (absl::Status status =
          cmaps::WriteInitialMapsCsv(maps->maps, maps->shape_names, out);
      !status.ok()) {
    std::fprintf(stderr, "cmaps-make-initial-maps: %s\n", status.ToString().c_str());
    return 1;
  }
  std::fprintf(stderr, "cmaps-make-initial-maps: %zu shapes, %s -> %s\n",
               maps->shape_names.size(), maps->summary.BriefReport().c_str(),
               out.c_str());
  return 0;
}
