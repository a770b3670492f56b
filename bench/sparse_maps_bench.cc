// sparse_maps_bench: issue 13's table. Sparse keypoint initial maps made from ground
// truth (bench/sparse/keypoint_maps.h: K keypoints by farthest-point sampling, a
// fraction of random correspondences, a fraction of whole maps flipped left-right)
// are synchronised by the two classic references (bench/sparse/permutation_sync.h:
// spectral, Pachauri et al. 2013; projected power method) and by cmaps (the build's
// stages after preprocessing, pipeline/build_pipeline.h BuildMaps, from the same maps
// snapped to samples as the CSV importer does), with the sparse-map step off (the
// pipeline before issue 13), with the step on the given pairs only, and as configured
// by default (up to 24 shapes the step reads every ordered pair back), and with the
// maps as guides of the built-in matcher (cmaps-matcher, `--refine-with-matcher`,
// pipeline/guided_initial_maps.h).
//
//   sparse_maps_bench [--collection DIR] [--shapes N | --class PREFIX] [--samples M]
//       [--keypoints K] [--random 0.3,0.5,0.7] [--flip F] [--pairs all,knn:6]
//       [--seed S]
//       [--methods input,spectral,power,cmaps-off,cmaps-given,cmaps,cmaps-matcher]
//       [--help]
//
// Errors: mean geodesic error / sqrt(area) over every template point of every ordered
// pair (../shared/data protocol). The references' and the input's keypoint maps are
// extended to vertices by each vertex's nearest keypoint, cmaps's sample maps by each
// vertex's nearest sample (the paper's protocol). "input" scores the given pairs only.
// Exits 0 with a message when the data is absent.
#include <omp.h>

#include <algorithm>
#include <chrono>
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
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"
#include "absl/strings/string_view.h"
#include "bench_flags.h"
#include "cmaps/base/progress.h"
#include "cmaps/eval/ground_truth.h"
#include "cmaps/maps/vertex_map.h"
#include "cmaps/mesh/mesh_io.h"
#include "cmaps/pipeline/build_pipeline.h"
#include "cmaps/pipeline/collection_evaluation.h"
#include "cmaps/pipeline/guided_initial_maps.h"
#include "command_line.h"
#include "sparse/keypoint_maps.h"
#include "sparse/permutation_sync.h"

namespace {

using cmaps::bench::KeypointMap;

constexpr char kProgram[] = "sparse_maps_bench";

int Fail(const absl::Status& status) {
  std::fprintf(stderr, "%s: %s\n", kProgram, status.ToString().c_str());
  return 1;
}

bool HasMeshExtension(const std::filesystem::path& path) {
  const std::string ext = absl::AsciiStrToLower(path.extension().string());
  return ext == ".off" || ext == ".ply" || ext == ".obj" || ext == ".stl";
}

bool InClass(const std::string& name, const std::string& prefix) {
  return name.size() > prefix.size() && absl::StartsWith(name, prefix) &&
         absl::ascii_isdigit(static_cast<unsigned char>(name[prefix.size()]));
}

double Seconds(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

struct Flags {
  std::filesystem::path collection =
      std::filesystem::path(CMAPS_SHARED_DATA_DIR) / "faust5k";
  int num_shapes = 20;
  std::string class_prefix;
  int samples = 512;
  int keypoints = 128;
  std::vector<double> random = {0.3, 0.5, 0.7};
  double flip = 0.2;
  std::vector<int> degrees = {0, 6};  // 0: all pairs
  uint64_t seed = 1;
  std::vector<std::string> methods = {
      "input", "spectral", "power", "cmaps-off", "cmaps-given", "cmaps", "cmaps-matcher"};
  bool Has(absl::string_view method) const {
    return std::find(methods.begin(), methods.end(), method) != methods.end();
  }
};

constexpr char kUsage[] =
    "usage: sparse_maps_bench [options]\n"
    "  --collection DIR              the meshes and their ground truth "
    "(../shared/data/faust5k)\n"
    "  --shapes N | --class PREFIX   which meshes (default: 20)\n"
    "  --samples M                   samples per shape for cmaps (512)\n"
    "  --keypoints K                 keypoints per shape (128)\n"
    "  --random F,F,...              fractions of random correspondences (0.3,0.5,0.7)\n"
    "  --flip F                      fraction of maps flipped left-right (0.2)\n"
    "  --pairs all|knn:K,...         pair graphs: all ordered pairs or valence about K "
    "(all,knn:6)\n"
    "  --seed S                      seed (1)\n"
    "  --methods M,M,...             of input,spectral,power,cmaps-off,cmaps-given,\n"
    "                                cmaps,cmaps-matcher (all; cmaps-given: the sparse\n"
    "                                step on the given pairs only; cmaps-matcher: the\n"
    "                                maps guide the built-in matcher)\n";

bool BadList(const char* flag, const std::string& value, const char* expected) {
  std::fprintf(stderr, "%s: --%s must be %s, got '%s'\n", kProgram, flag, expected,
               value.c_str());
  return false;
}

// --random F,F,...: each a fraction in [0, 1].
bool ReadRandom(const cmaps::cli::ParsedFlags& flags, std::vector<double>* random) {
  const std::optional<std::string> value = flags.Get("random");
  if (!value) return true;
  random->clear();
  for (absl::string_view part : absl::StrSplit(*value, ',')) {
    double r = 0.0;
    if (!absl::SimpleAtod(part, &r) || !(r >= 0.0 && r <= 1.0))
      return BadList("random", *value, "fractions in [0, 1] separated by commas");
    random->push_back(r);
  }
  return true;
}

// --pairs all|knn:K,...: 0 stands for all ordered pairs.
bool ReadPairs(const cmaps::cli::ParsedFlags& flags, std::vector<int>* degrees) {
  const std::optional<std::string> value = flags.Get("pairs");
  if (!value) return true;
  degrees->clear();
  for (absl::string_view part : absl::StrSplit(*value, ',')) {
    const std::optional<int> degree = cmaps::bench::ParseGraphDegree(part);
    if (!degree)
      return BadList("pairs", *value, "all or knn:K (K >= 1) separated by commas");
    degrees->push_back(*degree);
  }
  return true;
}

// --methods M,M,...: each one of kMethods.
bool ReadMethods(const cmaps::cli::ParsedFlags& flags,
                 std::vector<std::string>* methods) {
  const std::vector<std::string> known = Flags().methods;  // the default: all of them
  const std::optional<std::string> value = flags.Get("methods");
  if (!value) return true;
  *methods = absl::StrSplit(*value, ',');
  for (const std::string& method : *methods) {
    if (std::find(known.begin(), known.end(), method) == known.end()) {
      return BadList(
          "methods", *value,
          absl::StrCat("of ", absl::StrJoin(known, ","), " separated by commas").c_str());
    }
  }
  return true;
}

// Fills `f` from the command line; false (after printing why) on a bad flag or value.
bool ReadFlags(const cmaps::cli::ParsedFlags& flags, Flags& f) {
  if (flags.Has("collection")) f.collection = *flags.Get("collection");
  f.class_prefix = flags.Get("class").value_or("");
  constexpr int kMaxInt = std::numeric_limits<int>::max();
  return cmaps::bench::ReadInt(kProgram, flags, "shapes", 2, kMaxInt, &f.num_shapes) &&
         cmaps::bench::ReadInt(kProgram, flags, "samples", 1, kMaxInt, &f.samples) &&
         cmaps::bench::ReadInt(kProgram, flags, "keypoints", 2, kMaxInt, &f.keypoints) &&
         cmaps::bench::ReadDouble(kProgram, flags, "flip", 0.0, 1.0, &f.flip) &&
         ReadRandom(flags, &f.random) && ReadPairs(flags, &f.degrees) &&
         ReadMethods(flags, &f.methods) &&
         cmaps::bench::ReadSeed(kProgram, flags, &f.seed);
}

std::vector<std::filesystem::path> SelectFiles(const Flags& f) {
  std::error_code error;
  std::vector<std::filesystem::path> all;
  for (const auto& entry : std::filesystem::directory_iterator(f.collection, error)) {
    if (entry.is_regular_file() && HasMeshExtension(entry.path()))
      all.push_back(entry.path());
  }
  std::sort(all.begin(), all.end());
  std::vector<std::filesystem::path> files;
  if (!f.class_prefix.empty()) {
    for (const auto& path : all) {
      if (InClass(path.stem().string(), f.class_prefix)) files.push_back(path);
    }
  } else if (static_cast<int>(all.size()) >= f.num_shapes) {
    for (int i = 0; i < f.num_shapes; ++i)
      files.push_back(all[i * (all.size() / f.num_shapes)]);
  }
  return files;
}

absl::StatusOr<std::vector<cmaps::Shape>> Preprocess(
    const std::vector<std::filesystem::path>& files, int samples) {
  const int n = static_cast<int>(files.size());
  std::vector<absl::StatusOr<cmaps::Shape>> results(n, absl::UnknownError("not run"));
  cmaps::PreprocessOptions options;
  options.num_samples = samples;
#pragma omp parallel for schedule(dynamic, 1)
  for (int i = 0; i < n; ++i) {
    absl::StatusOr<cmaps::TriangleMesh> mesh = cmaps::LoadMesh(files[i]);
    results[i] = mesh.ok() ? cmaps::PreprocessShape(*std::move(mesh), options)
                           : absl::StatusOr<cmaps::Shape>(mesh.status());
  }
  std::vector<cmaps::Shape> shapes;
  for (auto& result : results) {
    if (!result.ok()) return result.status();
    shapes.push_back(*std::move(result));
  }
  return shapes;
}

// The keypoint maps snapped to samples, as the CSV importer does.
absl::StatusOr<cmaps::ModelGraph> ToModelGraph(
    const std::vector<cmaps::Shape>& shapes, const std::vector<cmaps::VertexMap>& maps) {
  std::vector<int> samples;
  for (const cmaps::Shape& shape : shapes) samples.push_back(shape.num_samples());
  cmaps::ModelGraph graph(static_cast<int>(shapes.size()));
  for (const cmaps::VertexMap& map : maps) {
    absl::StatusOr<cmaps::InitialMap> snapped =
        cmaps::SnapToSamples(map, shapes[map.source], shapes[map.target]);
    if (!snapped.ok()) return snapped.status();
    if (absl::Status s = graph.AddMap(*std::move(snapped), samples); !s.ok()) return s;
  }
  return graph;
}

struct Cell {
  double mean = -1.0;    // -1: not run
  double seconds = 0.0;  // the method's synchronisation time
  std::string note;      // e.g. the number of bases
};

void Print(const Cell& cell) {
  if (cell.mean < 0.0) {
    std::printf(" | -");
  } else {
    std::printf(" | %.4f", cell.mean);
  }
}

}  // namespace

int main(int argc, char** argv) {
  const std::optional<cmaps::cli::ParsedFlags> parsed =
      cmaps::bench::ParseBenchFlags(kProgram, argc, argv,
                                    {{"help", false},
                                     {"collection", true},
                                     {"shapes", true},
                                     {"class", true},
                                     {"samples", true},
                                     {"keypoints", true},
                                     {"random", true},
                                     {"flip", true},
                                     {"pairs", true},
                                     {"seed", true},
                                     {"methods", true}});
  if (!parsed) return 2;
  if (parsed->Has("help")) {
    std::fputs(kUsage, stdout);
    return 0;
  }
  Flags flags;
  if (!ReadFlags(*parsed, flags)) return 2;
  std::error_code error;
  if (!std::filesystem::is_directory(flags.collection, error)) {
    std::printf("sparse_maps_bench: %s is absent, nothing to measure\n",
                flags.collection.string().c_str());
    return 0;
  }
  const std::vector<std::filesystem::path> files = SelectFiles(flags);
  if (files.size() < 2) return Fail(absl::InvalidArgumentError("fewer than 2 meshes"));

  auto start = std::chrono::steady_clock::now();
  absl::StatusOr<std::vector<cmaps::Shape>> shapes = Preprocess(files, flags.samples);
  if (!shapes.ok()) return Fail(shapes.status());
  std::vector<cmaps::ShapeGroundTruth> truth;
  for (size_t i = 0; i < files.size(); ++i) {
    absl::StatusOr<cmaps::ShapeGroundTruth> gt = cmaps::ReadTemplateGroundTruth(
        flags.collection, (*shapes)[i].name, (*shapes)[i].mesh.num_vertices());
    if (!gt.ok()) return Fail(gt.status());
    truth.push_back(*std::move(gt));
  }
  std::vector<cmaps::TriangleMesh> meshes;
  for (const cmaps::Shape& shape : *shapes) meshes.push_back(shape.mesh);
  absl::StatusOr<cmaps::bench::KeypointCollection> keypoints =
      cmaps::bench::MakeKeypointCollection(meshes, truth, flags.keypoints);
  if (!keypoints.ok()) return Fail(keypoints.status());
  const int n = static_cast<int>(shapes->size());
  std::fprintf(stderr,
               "sparse_maps_bench: %d shapes, M = %d, K = %d, prepared in %.1f s\n", n,
               flags.samples, flags.keypoints, Seconds(start));

  cmaps::BuiltCollection collection;
  collection.shapes = *std::move(shapes);
  collection.sigma = cmaps::CollectionSigma(collection.shapes);

  std::printf(
      "%s, %d shapes, M = %d, %d keypoints, %.0f%% of the maps flipped, seed %llu\n",
      flags.collection.filename().string().c_str(), n, flags.samples, flags.keypoints,
      100.0 * flags.flip, static_cast<unsigned long long>(flags.seed));
  std::printf(
      "\n| pairs | random | input | spectral | power | cmaps (sparse step off) "
      "| cmaps (given pairs) | cmaps | cmaps, guided matcher | seconds: spectral / power "
      "/ cmaps sync / guided | cmaps bases "
      "|\n|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const int degree : flags.degrees) {
    for (const double random : flags.random) {
      cmaps::bench::KeypointMapsOptions options;
      options.random_fraction = random;
      options.flip_fraction = flags.flip;
      options.degree = degree;
      options.seed = flags.seed;
      absl::StatusOr<std::vector<KeypointMap>> maps =
          cmaps::bench::MakeKeypointMaps(*keypoints, options);
      if (!maps.ok()) return Fail(maps.status());
      Cell input, spectral, power, plain, given, cmaps_cell, guided;
      const auto evaluate = [&](const std::vector<KeypointMap>& m, Cell& cell) {
        absl::StatusOr<cmaps::bench::KeypointMapsAccuracy> accuracy =
            cmaps::bench::EvaluateKeypointMaps(collection.shapes, truth, *keypoints, m);
        if (!accuracy.ok()) return accuracy.status();
        cell.mean = accuracy->plain.mean;
        return absl::OkStatus();
      };
      if (flags.Has("input")) {
        if (absl::Status s = evaluate(*maps, input); !s.ok()) return Fail(s);
      }
      if (flags.Has("spectral")) {
        absl::StatusOr<cmaps::bench::PermutationSync> sync =
            cmaps::bench::SpectralSynchronization(n, flags.keypoints, *maps);
        if (!sync.ok()) return Fail(sync.status());
        spectral.seconds = sync->seconds;
        if (absl::Status s = evaluate(AllPairMaps(*sync), spectral); !s.ok())
          return Fail(s);
      }
      if (flags.Has("power")) {
        absl::StatusOr<cmaps::bench::PermutationSync> sync =
            cmaps::bench::ProjectedPowerSynchronization(n, flags.keypoints, *maps);
        if (!sync.ok()) return Fail(sync.status());
        power.seconds = sync->seconds;
        power.note = std::to_string(sync->iterations);
        if (absl::Status s = evaluate(AllPairMaps(*sync), power); !s.ok()) return Fail(s);
      }
      // cmaps without the sparse step, with it on the given pairs, and as by default.
      struct Variant {
        const char* method;
        Cell* cell;
        cmaps::SparseMapsMode mode;
        int complete_graph_max_shapes;
        bool guide_matcher = false;
      };
      const int every_pair = cmaps::SparseMapsOptions().complete_graph_max_shapes;
      for (const Variant& v :
           {Variant{"cmaps-off", &plain, cmaps::SparseMapsMode::kOff, every_pair},
            Variant{"cmaps-given", &given, cmaps::SparseMapsMode::kAuto, 0},
            Variant{"cmaps", &cmaps_cell, cmaps::SparseMapsMode::kAuto, every_pair},
            Variant{"cmaps-matcher", &guided, cmaps::SparseMapsMode::kAuto, every_pair,
                    true}}) {
        Cell& cell = *v.cell;
        if (!flags.Has(v.method)) continue;
        absl::StatusOr<cmaps::ModelGraph> graph =
            ToModelGraph(collection.shapes, ToVertexMaps(*keypoints, *maps));
        if (!graph.ok()) return Fail(graph.status());
        const auto guided_start = std::chrono::steady_clock::now();
        if (v.guide_matcher) {
          graph = cmaps::GuidedInitialMaps(*graph, collection.shapes, collection.sigma,
                                           cmaps::GuidedInitialMapsOptions{});
          if (!graph.ok()) return Fail(graph.status());
        }
        const double guided_seconds = Seconds(guided_start);
        cmaps::ConsistentMapsOptions maps_options;
        maps_options.sparse.mode = v.mode;
        maps_options.sparse.complete_graph_max_shapes = v.complete_graph_max_shapes;
        cmaps::NullProgress progress;
        cmaps::BuildSummary summary;
        if (absl::Status s = cmaps::BuildMaps(collection, *std::move(graph), maps_options,
                                              progress, &summary);
            !s.ok()) {
          return Fail(s);
        }
        const cmaps::ConsistentMapsSummary& m = summary.maps;
        cell.seconds = guided_seconds + m.sparse_seconds + m.soft_maps_seconds +
                       m.joint_maps_seconds + m.network_seconds + m.index_seconds;
        cell.note = std::to_string(m.kept_iterations);
        absl::StatusOr<cmaps::CollectionAccuracy> accuracy =
            cmaps::EvaluateCollection(collection, truth);
        if (!accuracy.ok()) return Fail(accuracy.status());
        cell.mean = accuracy->consistent.plain.mean;
        std::fprintf(stderr, "  %s\n", m.BriefReport().c_str());
      }
      std::printf("| %s | %.0f%%",
                  degree == 0 ? "all" : ("knn:" + std::to_string(degree)).c_str(),
                  100.0 * random);
      for (const Cell* cell :
           {&input, &spectral, &power, &plain, &given, &cmaps_cell, &guided})
        Print(*cell);
      std::printf(" | %.2f / %.2f / %.2f / %.2f | %s / %s / %s / %s |\n",
                  spectral.seconds, power.seconds, cmaps_cell.seconds, guided.seconds,
                  plain.note.c_str(), given.note.c_str(), cmaps_cell.note.c_str(),
                  guided.note.c_str());
      std::fflush(stdout);
    }
  }
  return 0;
}
