// cmaps-make-initial-maps: writes initial maps for experiments as CSV (the format of
// cmaps/maps/initial_map_csv.h), from a benchmark folder's ground truth with seeded,
// controlled corruption (cmaps/maps/corruption.h). Example:
//
//   cmaps-make-initial-maps --collection ../shared/data/faust5k --shapes all
//       --pairs knn:4 --wrong 0.3 --jitter 0.1 --flip 0.2 --seed 1 --out maps.csv
#include <cstdio>
#include <string>
#include <vector>

#include "absl/strings/numbers.h"
#include "absl/strings/str_split.h"
#include "absl/strings/string_view.h"
#include "cmaps/maps/initial_map_csv.h"
#include "cmaps/maps/synthetic_initial_maps.h"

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

}  // namespace

int main(int argc, char** argv) {
  std::string collection, out;
  cmaps::SyntheticMapsOptions options;
  for (int a = 1; a < argc; ++a) {
    const absl::string_view flag = argv[a];
    if (flag == "--help" || flag == "-h") {
      std::fputs(kUsage, stdout);
      return 0;
    }
    if (a + 1 >= argc) return Usage(std::string("missing value for ") + argv[a]);
    const absl::string_view value = argv[++a];
    const std::string bad =
        "bad value '" + std::string(value) + "' for " + std::string(flag);
    if (flag == "--collection") {
      collection = std::string(value);
    } else if (flag == "--out") {
      out = std::string(value);
    } else if (flag == "--shapes") {
      options.shapes.clear();
      if (value != "all") {
        for (absl::string_view name : absl::StrSplit(value, ',', absl::SkipEmpty())) {
          options.shapes.emplace_back(name);
        }
        if (options.shapes.empty()) return Usage(bad);
      }
    } else if (flag == "--pairs") {
      if (value == "all") {
        options.pairs.degree = 0;
      } else if (value.size() > 4 && value.substr(0, 4) == "knn:") {
        if (!absl::SimpleAtoi(value.substr(4), &options.pairs.degree) ||
            options.pairs.degree < 1) {
          return Usage(bad);
        }
      } else {
        return Usage(bad);
      }
    } else if (flag == "--wrong") {
      if (!absl::SimpleAtod(value, &options.corruption.wrong_fraction)) return Usage(bad);
    } else if (flag == "--wrong-patch-rings") {
      if (!absl::SimpleAtoi(value, &options.corruption.wrong_patch_rings)) {
        return Usage(bad);
      }
    } else if (flag == "--jitter") {
      if (!absl::SimpleAtod(value, &options.corruption.jitter_fraction))
        return Usage(bad);
    } else if (flag == "--jitter-rings") {
      if (!absl::SimpleAtoi(value, &options.corruption.jitter_rings)) return Usage(bad);
    } else if (flag == "--flip") {
      if (!absl::SimpleAtod(value, &options.corruption.flip_fraction)) return Usage(bad);
    } else if (flag == "--weight") {
      if (!absl::SimpleAtod(value, &options.corruption.weight)) return Usage(bad);
    } else if (flag == "--seed") {
      uint64_t seed = 0;
      if (!absl::SimpleAtoi(value, &seed)) return Usage(bad);
      options.pairs.seed = seed;
      options.corruption.seed = seed;
    } else if (flag == "--gt") {
      if (value == "auto") {
        options.ground_truth = cmaps::GroundTruthSource::kAuto;
      } else if (value == "template") {
        options.ground_truth = cmaps::GroundTruthSource::kTemplate;
      } else if (value == "identity") {
        options.ground_truth = cmaps::GroundTruthSource::kIdentity;
      } else {
        return Usage(bad);
      }
    } else {
      return Usage("unknown flag " + std::string(flag));
    }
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
