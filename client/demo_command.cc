// `cmaps demo`: generates the built-in default collection (figures with known ground
// truth), writes it as files, runs `cmaps build`'s pipeline on those files from the
// meshes alone, and reports the quality and the accuracy of the maps it found.
#include <cstdio>
#include <filesystem>

#include "absl/strings/str_cat.h"
#include "cmaps/collection/default_collection.h"
#include "cmaps/pipeline/build_pipeline.h"
#include "cmaps/pipeline/collection_evaluation.h"
#include "cmaps/pipeline/shape_files.h"
#include "cmaps/pipeline/snapshot_conversion.h"
#include "cmaps/pipeline/summary_json.h"
#include "command_line.h"
#include "commands.h"
#include "stderr_progress.h"

namespace cmaps::cli {

const char kDemoHelp[] =
    R"(usage: cmaps demo [--dir DIR] [--shapes N] [--seed S] [--samples M] [--dense]
                  [--quiet]

Generates the default collection (N articulated figures with ground truth, default 12)
into DIR (default build/demo), builds its network from the meshes alone into
DIR/collection.cmaps (summary in DIR/summary.json), and prints the network's quality
(the paper's Table 1 columns) and the accuracy of the initial and consistent maps
against the ground truth (geodesic error / sqrt(area), vertices snapped to samples).
--dense also evaluates both made dense on every vertex (what `cmaps export --level
vertices` writes), without snapping: about a minute more for the 12 default figures.
)";

int RunDemo(const Command& command, const ParsedFlags& flags) {
  DefaultCollectionOptions generator;
  const absl::StatusOr<int> shapes =
      flags.GetInt("shapes", generator.num_shapes, 8, 1000);
  const absl::StatusOr<int> seed = flags.GetInt("seed", 2012, 0, 1 << 30);
  const absl::StatusOr<int> samples = flags.GetInt("samples", 512, 16, 8192);
  for (const absl::Status& status : {shapes.status(), seed.status(), samples.status()}) {
    if (!status.ok()) return UsageError(command, status.message());
  }
  generator.num_shapes = *shapes;
  generator.seed = static_cast<uint64_t>(*seed);
  const std::filesystem::path dir = flags.Get("dir").value_or("build/demo");

  const absl::StatusOr<GeneratedCollection> generated =
      GenerateDefaultCollection(generator);
  if (!generated.ok()) return Failure(command, generated.status().message());
  std::error_code error;
  std::filesystem::create_directories(dir, error);
  if (error) return Failure(command, absl::StrCat("cannot create ", dir.string()));
  if (absl::Status status = WriteCollection(*generated, dir); !status.ok()) {
    return Failure(command, status.message());
  }
  std::printf("default collection: %zu figures with ground truth written to %s\n",
              generated->meshes.size(), dir.c_str());

  const absl::StatusOr<std::vector<std::filesystem::path>> files =
      ExpandShapePaths(std::vector<std::string>{dir.string()});
  if (!files.ok()) return Failure(command, files.status().message());
  BuildOptions options;
  options.preprocess.num_samples = *samples;
  StderrProgress progress(flags.Has("quiet"));
  BuildSummary summary;
  const absl::StatusOr<BuiltCollection> collection =
      BuildCollection(*files, options, progress, &summary);
  if (!collection.ok()) return Failure(command, collection.status().message());
  const std::filesystem::path out = dir / "collection.cmaps";
  if (absl::Status status = ToSnapshot(*collection).WriteAtomically(out); !status.ok()) {
    return Failure(command, status.message());
  }
  if (absl::Status status = WriteFileAtomically(dir / "summary.json",
                                                BuildSummaryJson(summary, *collection));
      !status.ok()) {
    return Failure(command, status.message());
  }

  // Ground truth in the order the build read the shapes (sorted file names).
  std::vector<ShapeGroundTruth> ground_truth;
  for (const Shape& shape : collection->shapes) {
    for (size_t k = 0; k < generated->meshes.size(); ++k) {
      if (generated->meshes[k].name == shape.name) {
        ground_truth.push_back(generated->ground_truth[k]);
      }
    }
  }
  CollectionEvaluationOptions evaluation;
  evaluation.dense_vertex_maps = flags.Has("dense");
  const absl::StatusOr<CollectionAccuracy> accuracy =
      EvaluateCollection(*collection, ground_truth, evaluation, &progress);
  if (!accuracy.ok()) return Failure(command, accuracy.status().message());

  std::printf("\n%s\n%s\n", summary.BriefReport().c_str(),
              summary.maps.BriefReport().c_str());
  std::printf("\nquality of the network (Table 1 columns, units of sigma):\n%s",
              QualityTable(*collection, collection->maps->quality).c_str());
  std::printf("\naccuracy against the ground truth (%s):\n%s",
              evaluation.dense_vertex_maps
                  ? "geodesic error / sqrt(area); sample maps snapped, dense rows not"
                  : "geodesic error / sqrt(area), vertices snapped to samples",
              accuracy->Report(collection->shapes).c_str());
  std::printf("\nwrote %s and %s\n", out.c_str(), (dir / "summary.json").c_str());
  return kExitOk;
}

}  // namespace cmaps::cli
