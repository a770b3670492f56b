// cmaps-make-sparse-maps: writes sparse keypoint initial maps (bench/sparse/
// keypoint_maps.h) as the initial-maps CSV that `cmaps build --initial-maps` reads.
// Example (issue 13's hardest setting on FAUST-20):
//
//   cmaps-make-sparse-maps --collection ../shared/data/faust5k --shapes 20
//       --keypoints 128 --random 0.7 --flip 0.2 --pairs knn:6 --seed 1 --out maps.csv
//
// --shapes N takes every (count / N)-th mesh in name order, --class PREFIX every mesh
// whose name is PREFIX followed by a digit (a TOSCA class). The shapes' files are
// printed on stdout, one per line, for `cmaps build --shapes`.
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/string_view.h"
#include "bench_flags.h"
#include "cmaps/eval/ground_truth.h"
#include "cmaps/maps/initial_map_csv.h"
#include "cmaps/mesh/mesh_io.h"
#include "command_line.h"
#include "sparse/keypoint_maps.h"

namespace {

constexpr char kProgram[] = "cmaps-make-sparse-maps";
constexpr char kUsage[] =
    "usage: cmaps-make-sparse-maps --collection DIR --out FILE.csv [options]\n"
    "  --shapes N | --class PREFIX   which meshes (default: 20)\n"
    "  --keypoints K                 keypoints per shape (128)\n"
    "  --random F                    fraction of random correspondences per map (0)\n"
    "  --flip F                      fraction of maps flipped left-right (0)\n"
    "  --pairs all|knn:K             all ordered pairs (default) or valence about K\n"
    "  --seed S                      seed (1)\n";

// After an error already printed by the flag helpers, or with `message`: the usage on
// stderr and exit code 2.
int Usage(const std::string& message = "") {
  if (!message.empty()) std::fprintf(stderr, "%s: %s\n", kProgram, message.c_str());
  std::fputs(kUsage, stderr);
  return 2;
}

// --pairs all|knn:K (K >= 1); `*degree` is 0 for all ordered pairs.
bool ReadPairs(const cmaps::cli::ParsedFlags& flags, int* degree) {
  const std::optional<std::string> pairs = flags.Get("pairs");
  if (!pairs) return true;
  if (const std::optional<int> parsed = cmaps::bench::ParseGraphDegree(*pairs)) {
    *degree = *parsed;
    return true;
  }
  std::fprintf(stderr, "%s: --pairs must be all or knn:K, got '%s'\n", kProgram,
               pairs->c_str());
  return false;
}

int Fail(const absl::Status& status) {
  std::fprintf(stderr, "%s: %s\n", kProgram, status.ToString().c_str());
  return 1;
}

bool IsMesh(const std::filesystem::path& path) {
  const std::string ext = absl::AsciiStrToLower(path.extension().string());
  return ext == ".off" || ext == ".ply" || ext == ".obj" || ext == ".stl";
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 2 && absl::string_view(argv[1]) == "-h") {
    std::fputs(kUsage, stdout);
    return 0;
  }
  const std::optional<cmaps::cli::ParsedFlags> flags =
      cmaps::bench::ParseBenchFlags(kProgram, argc, argv,
                                    {{"help", false},
                                     {"collection", true},
                                     {"out", true},
                                     {"shapes", true},
                                     {"class", true},
                                     {"keypoints", true},
                                     {"random", true},
                                     {"flip", true},
                                     {"pairs", true},
                                     {"seed", true}});
  if (!flags) return Usage();
  if (flags->Has("help")) {
    std::fputs(kUsage, stdout);
    return 0;
  }
  const std::filesystem::path collection = flags->Get("collection").value_or("");
  const std::filesystem::path out = flags->Get("out").value_or("");
  const std::string class_prefix = flags->Get("class").value_or("");
  int num_shapes = 20, keypoints = 128;
  cmaps::bench::KeypointMapsOptions options;
  constexpr int kMaxInt = std::numeric_limits<int>::max();
  const bool ok =
      cmaps::bench::ReadInt(kProgram, *flags, "shapes", 2, kMaxInt, &num_shapes) &&
      cmaps::bench::ReadInt(kProgram, *flags, "keypoints", 2, kMaxInt, &keypoints) &&
      cmaps::bench::ReadDouble(kProgram, *flags, "random", 0.0, 1.0,
                               &options.random_fraction) &&
      cmaps::bench::ReadDouble(kProgram, *flags, "flip", 0.0, 1.0,
                               &options.flip_fraction) &&
      ReadPairs(*flags, &options.degree) &&
      cmaps::bench::ReadSeed(kProgram, *flags, &options.seed);
  if (!ok) return Usage();
  if (collection.empty() || out.empty())
    return Usage("--collection and --out are required");

  std::error_code error;
  std::vector<std::filesystem::path> all, files;
  for (const auto& entry : std::filesystem::directory_iterator(collection, error)) {
    if (entry.is_regular_file() && IsMesh(entry.path())) all.push_back(entry.path());
  }
  if (error)
    return Fail(absl::NotFoundError(collection.string() + ": " + error.message()));
  std::sort(all.begin(), all.end());
  for (size_t i = 0; i < all.size(); ++i) {
    const std::string stem = all[i].stem().string();
    if (!class_prefix.empty()) {
      if (stem.size() > class_prefix.size() && absl::StartsWith(stem, class_prefix) &&
          absl::ascii_isdigit(static_cast<unsigned char>(stem[class_prefix.size()]))) {
        files.push_back(all[i]);
      }
    } else if (static_cast<int>(all.size()) >= num_shapes &&
               i % (all.size() / num_shapes) == 0 &&
               static_cast<int>(files.size()) < num_shapes) {
      files.push_back(all[i]);
    }
  }
  if (files.size() < 2) return Usage("fewer than 2 meshes selected");

  std::vector<cmaps::TriangleMesh> meshes;
  std::vector<cmaps::ShapeGroundTruth> truth;
  std::vector<std::string> names;
  for (const auto& path : files) {
    absl::StatusOr<cmaps::TriangleMesh> mesh = cmaps::LoadMesh(path);
    if (!mesh.ok()) return Fail(mesh.status());
    absl::StatusOr<cmaps::ShapeGroundTruth> gt = cmaps::ReadTemplateGroundTruth(
        collection, path.stem().string(), mesh->num_vertices());
    if (!gt.ok()) return Fail(gt.status());
    names.push_back(path.stem().string());
    meshes.push_back(*std::move(mesh));
    truth.push_back(*std::move(gt));
  }
  absl::StatusOr<cmaps::bench::KeypointCollection> collection_keypoints =
      cmaps::bench::MakeKeypointCollection(meshes, truth, keypoints);
  if (!collection_keypoints.ok()) return Fail(collection_keypoints.status());
  cmaps::bench::KeypointMapsSummary summary;
  absl::StatusOr<std::vector<cmaps::bench::KeypointMap>> maps =
      cmaps::bench::MakeKeypointMaps(*collection_keypoints, options, &summary);
  if (!maps.ok()) return Fail(maps.status());
  const std::vector<cmaps::VertexMap> vertex_maps =
      cmaps::bench::ToVertexMaps(*collection_keypoints, *maps);
  if (absl::Status s = cmaps::WriteInitialMapsCsv(vertex_maps, names, out); !s.ok()) {
    return Fail(s);
  }
  std::fprintf(stderr, "cmaps-make-sparse-maps: %s -> %s\n",
               summary.BriefReport().c_str(), out.string().c_str());
  for (const auto& path : files) std::printf("%s\n", path.string().c_str());
  return 0;
}
