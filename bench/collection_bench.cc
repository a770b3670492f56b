// collection_bench: the whole `cmaps build` pipeline (pipeline/build_pipeline.h) on a
// benchmark collection, with the stage times, the base shapes, the peak memory and the
// accuracy of the initial maps, the consistent maps (phi_ij, eq 15) and the simple
// alternative (composition through the single best base), plain and flip-tolerant
// (pipeline/collection_evaluation.h).
//
//   collection_bench [--collection DIR] [--shapes N | --class PREFIX] [--samples M]
//       [--initial matcher | --wrong F] [--pairs knn:K|all] [--patch R] [--seed S]
//       [--dense 0|1] [--max-bases B] [--iterations I] [--exponent P] [--row-cap R]
//       [--joint-iterations J] [--matcher-pairs all|knn:K] [--greedy-target-budget T]
//       [--prune 0|1] [--prune-sigma S] [--prune-relative R] [--extremities 0|1]
//
// Shapes: every (count / N)-th mesh of the folder in name order (FAUST-20 is
// `--shapes 20` on faust5k), or every mesh whose name starts with PREFIX followed by
// a digit (a TOSCA class: `--class cat`). Initial maps: from the ground truth with a
// fraction F of the rows of every map wrong (in patches of R rings, as the paper's
// Fig. 5; maps/synthetic_initial_maps.h) over a seeded K-regular pair graph, passed
// through the CSV importer like a user's maps; or computed from the meshes alone by
// the built-in matcher (`--initial matcher`). Defaults: faust5k, 20 shapes, M = 512,
// 20% wrong, knn:6, patches of 4 rings, seed 1. `--dense 1` also evaluates the
// consistent maps made dense on vertices (pipeline/dense_maps.h), without snapping. Exits
// 0 with a message when the data is absent. --iterations, --exponent and --row-cap
// override the diffusion's sharpening steps and climb exponent and its cap on entries per
// row (sync/diffusion.h, sync/sharpening.h), --joint-iterations the joint optimisation's
// climbing iterations (sync/joint_optimization.h), for experiments. --matcher-pairs
// picks the matcher's model graph (initial/initial_maps.h): every ordered pair, or each
// shape's K nearest shapes in descriptor space plus the spanning tree, at any n (the
// default: all pairs up to 24 shapes). --greedy-target-budget sets
// NetworkOptions::greedy_target_budget (0: the greedy measures the maps into every
// shape). --prune 0 switches the cycle pruning of the initial maps off, --prune-sigma
// and --prune-relative set its bounds (sync/cycle_pruning.h). --extremities 1 guides
// the matcher by the shapes' matched extremities (InitialMapOptions::match_extremities).
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/string_view.h"
#include "bench_flags.h"
#include "cmaps/base/progress.h"
#include "cmaps/eval/ground_truth.h"
#include "cmaps/maps/initial_map_csv.h"
#include "cmaps/maps/synthetic_initial_maps.h"
#include "cmaps/pipeline/build_pipeline.h"
#include "cmaps/pipeline/collection_evaluation.h"
#include "synthetic_maps_flags.h"

namespace {

int Fail(const absl::Status& status) {
  std::fprintf(stderr, "collection_bench: %s\n", status.ToString().c_str());
  return 1;
}

// One line per stage on stderr, so a long run shows where it is.
class StageLog final : public cmaps::ProgressSink {
 public:
  void BeginStage(std::string_view stage, int total) override {
    std::fprintf(stderr, "[%7.1f s] %.*s (%d)\n", Elapsed(),
                 static_cast<int>(stage.size()), stage.data(), total);
  }
  void Advance(int) override {}
  void Note(std::string_view message) override {
    std::fprintf(stderr, "[%7.1f s]   %.*s\n", Elapsed(),
                 static_cast<int>(message.size()), message.data());
  }

 private:
  double Elapsed() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_)
        .count();
  }
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

bool HasMeshExtension(const std::filesystem::path& path) {
  const std::string ext = absl::AsciiStrToLower(path.extension().string());
  return ext == ".off" || ext == ".ply" || ext == ".obj" || ext == ".stl";
}

// PREFIX followed by a digit: "cat" selects cat0..cat10, not "centaur0".
bool InClass(const std::string& name, const std::string& prefix) {
  return name.size() > prefix.size() && absl::StartsWith(name, prefix) &&
         absl::ascii_isdigit(static_cast<unsigned char>(name[prefix.size()]));
}

}  // namespace

int main(int argc, char** argv) {
  std::filesystem::path collection =
      std::filesystem::path(CMAPS_SHARED_DATA_DIR) / "faust5k";
  int num_shapes = 20;
  cmaps::CollectionEvaluationOptions evaluation;
  std::string class_prefix;
  bool matcher = false;
  cmaps::BuildOptions options;
  options.preprocess.num_samples = 512;
  cmaps::SyntheticMapsOptions synthetic;
  synthetic.pairs.degree = 6;
  synthetic.corruption.wrong_fraction = 0.2;
  synthetic.corruption.wrong_patch_rings = 4;
  constexpr char kProgram[] = "collection_bench";
  constexpr int kMaxInt = std::numeric_limits<int>::max();
  const std::optional<cmaps::cli::ParsedFlags> flags = cmaps::bench::ParseBenchFlags(
      kProgram, argc, argv,
      cmaps::bench::WithFlags({{"collection", true},
                               {"random-pairs", true},
                               {"extremities", true},
                               {"shapes", true},
                               {"class", true},
                               {"samples", true},
                               {"initial", true},
                               {"dense", true},
                               {"max-bases", true},
                               {"iterations", true},
                               {"joint-iterations", true},
                               {"exponent", true},
                               {"row-cap", true},
                               {"matcher-pairs", true},
                               {"greedy-target-budget", true},
                               {"prune", true},
                               {"prune-sigma", true},
                               {"prune-relative", true}},
                              cmaps::bench::SyntheticMapsFlagSpecs()));
  if (!flags) return 2;
  if (flags->Has("collection")) collection = *flags->Get("collection");
  class_prefix = flags->Get("class").value_or("");
  if (const std::optional<std::string> initial = flags->Get("initial")) {
    if (*initial != "matcher") {
      std::fprintf(stderr, "%s: --initial takes only 'matcher', got '%s'\n", kProgram,
                   initial->c_str());
      return 2;
    }
    matcher = true;
  }
  int dense = 0;
  int prune = 1;
  int extremities = 0;
  const bool ok =
      cmaps::bench::ReadInt(kProgram, *flags, "prune", 0, 1, &prune) &&
      cmaps::bench::ReadInt(kProgram, *flags, "extremities", 0, 1, &extremities) &&
      cmaps::bench::ReadDouble(kProgram, *flags, "prune-sigma", 0.0, 1e6,
                               &options.maps.pruning.min_score_sigma) &&
      cmaps::bench::ReadDouble(kProgram, *flags, "prune-relative", 1.0, 1e6,
                               &options.maps.pruning.relative_score) &&
      cmaps::bench::ReadSyntheticMapsFlags(kProgram, *flags, synthetic) &&
      cmaps::bench::ReadInt(kProgram, *flags, "shapes", 2, kMaxInt, &num_shapes) &&
      cmaps::bench::ReadInt(kProgram, *flags, "samples", 1, kMaxInt,
                            &options.preprocess.num_samples) &&
      cmaps::bench::ReadInt(kProgram, *flags, "dense", 0, 1, &dense) &&
      cmaps::bench::ReadInt(kProgram, *flags, "max-bases", 0, kMaxInt,
                            &options.maps.max_bases) &&
      cmaps::bench::ReadInt(kProgram, *flags, "greedy-target-budget", 0, kMaxInt,
                            &options.maps.network.greedy_target_budget) &&
      cmaps::bench::ReadInt(kProgram, *flags, "iterations", 0, kMaxInt,
                            &options.maps.diffusion.sharpening.max_iterations) &&
      cmaps::bench::ReadInt(kProgram, *flags, "joint-iterations", 0, kMaxInt,
                            &options.maps.joint.max_iterations) &&
      cmaps::bench::ReadDouble(kProgram, *flags, "exponent", 0.0, 1e6,
                               &options.maps.diffusion.sharpening.climb_exponent) &&
      cmaps::bench::ReadInt(kProgram, *flags, "row-cap", 0, kMaxInt,
                            &options.maps.diffusion.max_row_nonzeros);
  if (!ok) return 2;
  options.maps.pruning.enabled = prune == 1;
  options.initial.match_extremities = extremities == 1;
  if (const std::optional<std::string> word = flags->Get("matcher-pairs")) {
    const std::optional<int> degree = cmaps::bench::ParseGraphDegree(*word);
    if (!degree) {
      std::fprintf(stderr, "%s: --matcher-pairs takes all or knn:K, got '%s'\n", kProgram,
                   word->c_str());
      return 2;
    }
    options.initial.all_pairs_max_shapes = *degree == 0 ? 1000 : 2;
    if (*degree > 0) options.initial.num_neighbors = *degree;
  }
  if (!cmaps::bench::ReadInt(kProgram, *flags, "random-pairs", 0, kMaxInt,
                             &options.initial.num_random_neighbors))
    return 2;
  evaluation.dense_vertex_maps = dense == 1;
  std::error_code error;
  if (!std::filesystem::is_directory(collection, error)) {
    std::printf("collection_bench: %s is absent, nothing to measure\n",
                collection.string().c_str());
    return 0;
  }

  std::vector<std::filesystem::path> all;
  for (const auto& entry : std::filesystem::directory_iterator(collection, error)) {
    if (entry.is_regular_file() && HasMeshExtension(entry.path()))
      all.push_back(entry.path());
  }
  std::sort(all.begin(), all.end());
  std::vector<std::filesystem::path> files;
  if (!class_prefix.empty()) {
    for (const auto& path : all) {
      if (InClass(path.stem().string(), class_prefix)) files.push_back(path);
    }
  } else if (static_cast<int>(all.size()) >= num_shapes) {
    for (int i = 0; i < num_shapes; ++i)
      files.push_back(all[i * (all.size() / num_shapes)]);
  }
  if (files.size() < 2) {
    return Fail(absl::InvalidArgumentError("fewer than 2 meshes selected"));
  }
  for (const auto& path : files) synthetic.shapes.push_back(path.stem().string());

  const std::filesystem::path csv =
      std::filesystem::temp_directory_path() /
      ("collection_bench_" + std::to_string(::getpid()) + ".csv");
  if (!matcher) {
    absl::StatusOr<cmaps::SyntheticMaps> initial =
        cmaps::MakeSyntheticInitialMaps(collection, synthetic);
    if (!initial.ok()) return Fail(initial.status());
    if (absl::Status s =
            cmaps::WriteInitialMapsCsv(initial->maps, initial->shape_names, csv);
        !s.ok()) {
      return Fail(s);
    }
    std::printf("initial maps from the ground truth: %s\n",
                initial->summary.BriefReport().c_str());
    options.initial_maps_csv = csv;
  }

  StageLog progress;
  cmaps::BuildSummary summary;
  absl::StatusOr<cmaps::BuiltCollection> built =
      cmaps::BuildCollection(files, options, progress, &summary);
  std::filesystem::remove(csv, error);
  if (!built.ok()) return Fail(built.status());

  std::vector<cmaps::ShapeGroundTruth> truth;
  for (size_t i = 0; i < files.size(); ++i) {
    absl::StatusOr<cmaps::ShapeGroundTruth> gt = cmaps::ReadTemplateGroundTruth(
        collection, built->shapes[i].name, built->shapes[i].mesh.num_vertices());
    if (!gt.ok()) return Fail(gt.status());
    truth.push_back(*std::move(gt));
  }
  absl::StatusOr<cmaps::CollectionAccuracy> accuracy =
      cmaps::EvaluateCollection(*built, truth, evaluation, &progress);
  if (!accuracy.ok()) return Fail(accuracy.status());

  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  std::printf("\n%s\n%s\n", summary.BriefReport().c_str(),
              summary.maps.BriefReport().c_str());
  double sync = 0.0;
  std::printf("\nstage seconds:");
  for (const auto& [stage, seconds] : summary.stage_seconds) {
    std::printf(" %s %.2f", stage.c_str(), seconds);
    if (stage == "soft_maps" || stage == "joint_maps" || stage == "network" ||
        stage == "index") {
      sync += seconds;
    }
  }
  std::printf("\nsynchronisation (soft_maps + joint_maps + network + index): %.2f s\n",
              sync);
  std::printf("peak resident memory: %.0f MB\n", usage.ru_maxrss / 1024.0);
  if (const int kept = summary.maps.kept_iterations; kept > 0) {
    const cmaps::NetworkSummary& network = summary.maps.iterations[kept - 1].network;
    std::printf("network + index (what queries need): %.2f MB\n",
                network.network_bytes / 1048576.0);
  }
  std::printf("\n%s\n", accuracy->Report(built->shapes).c_str());
  return 0;
}
