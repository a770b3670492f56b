// snapshot_accuracy: the accuracy of a built snapshot against the ground truth of its
// collection folder (the protocol of ../shared/data/README.md, maps snapped to samples):
// the consistent maps phi_ij and the initial maps of M_init, over the maps into
// --targets target shapes drawn with --seed (every source for each; all targets when
// the collection has no more), for collections too large for n^2 pairs.
//
//   snapshot_accuracy --snapshot FILE --collection DIR [--targets K] [--seed S]
//
// DIR holds corres/<shape>.vts (and .sym.vts): faust5k, tosca5k, or a folder written
// by `cmaps demo`. Exits 1 naming the file on a missing or bad snapshot or ground truth.
#include <cstdio>
#include <string>
#include <vector>

#include "bench_flags.h"
#include "cmaps/eval/ground_truth.h"
#include "cmaps/pipeline/collection_evaluation.h"
#include "cmaps/pipeline/snapshot_conversion.h"
#include "cmaps/store/snapshot_file.h"

namespace {
constexpr char kProgram[] = "snapshot_accuracy";

int Fail(const absl::Status& status) {
  std::fprintf(stderr, "%s: %s\n", kProgram, status.ToString().c_str());
  return 1;
}
}  // namespace

int main(int argc, char** argv) {
  const std::optional<cmaps::cli::ParsedFlags> flags = cmaps::bench::ParseBenchFlags(
      kProgram, argc, argv,
      {{"snapshot", true}, {"collection", true}, {"targets", true}, {"seed", true}});
  if (!flags) return 2;
  const std::optional<std::string> snapshot = flags->Get("snapshot");
  const std::optional<std::string> collection = flags->Get("collection");
  if (!snapshot || !collection) {
    std::fprintf(stderr, "%s: --snapshot FILE and --collection DIR are required\n",
                 kProgram);
    return 2;
  }
  cmaps::CollectionEvaluationOptions options;
  options.max_targets = 50;
  if (!cmaps::bench::ReadInt(kProgram, *flags, "targets", 1, 1 << 30,
                             &options.max_targets) ||
      !cmaps::bench::ReadSeed(kProgram, *flags, &options.target_seed)) {
    return 2;
  }
  absl::StatusOr<cmaps::SnapshotFile> file = cmaps::SnapshotFile::Read(*snapshot);
  if (!file.ok()) return Fail(file.status());
  absl::StatusOr<cmaps::BuiltCollection> built = cmaps::FromSnapshot(*file);
  if (!built.ok()) return Fail(built.status());
  file = cmaps::SnapshotFile();  // the decoded collection is what is kept
  std::vector<cmaps::ShapeGroundTruth> truth;
  for (const cmaps::Shape& shape : built->shapes) {
    absl::StatusOr<cmaps::ShapeGroundTruth> gt = cmaps::ReadTemplateGroundTruth(
        *collection, shape.name, shape.mesh.num_vertices());
    if (!gt.ok()) return Fail(gt.status());
    truth.push_back(*std::move(gt));
  }
  absl::StatusOr<cmaps::CollectionAccuracy> accuracy =
      cmaps::EvaluateCollection(*built, truth, options);
  if (!accuracy.ok()) return Fail(accuracy.status());
  const int n = static_cast<int>(built->shapes.size());
  std::printf("%d shapes, maps into %d target(s) (seed %llu)\n%s", n,
              std::min(n, options.max_targets),
              static_cast<unsigned long long>(options.target_seed),
              accuracy->Report(built->shapes).c_str());
  return 0;
}
