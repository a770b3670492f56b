// The build of pipeline/build_pipeline.h as stages over a work directory, so that a
// build can be resumed after an interruption (SIGINT, SIGTERM, kill -9) and each stage
// can run as separate processes (the pods of a Kubernetes Indexed Job, docs/SCALE.md).
//
//   stage         unit of work            sharded   writes (DIR/<stage>/...)
//   preprocess    one input file          yes       the shape, or why it was skipped
//   spectra       one shape               yes       matcher spectrum, shape descriptor,
//                                                   dense-map data
//   initial_maps  one model-graph edge    yes       the matcher's map i -> j (with
//                                                   --initial-maps: the CSV, one unit)
//   maps          the collection          no        M_init, the network (Secs. 3-5)
//   assemble      the collection          no        the snapshot (--out)
//
// Why `maps` stays whole: its base-shape loop is sequential by the paper's rule (Sec.
// 2.3: base k+1 is chosen from the diffusion weights of bases 1..k, and the loop stops
// on the quality of the network built after each base), the diffusion of one base is a
// global propagation over the model graph, and the greedy of M_seed tries candidates one
// after the other against the same graph. `assemble` only concatenates.
//
// Every unit's result is a checksummed record written atomically (internal/work_dir.h);
// a unit whose record is already whole is not computed again, so any stage can be
// re-run, interrupted and resumed, and shards may run in any order or concurrently. A
// stage is complete when every unit has its record (DIR/<stage>.done then lists them).
// Records hold the exact bytes of the in-memory values, and each unit is computed by
// the same functions as in BuildCollection, so a staged build - resumed or sharded in
// any way - writes the same snapshot, byte for byte, as BuildCollection does for the
// same inputs and options.
#ifndef CMAPS_PIPELINE_BUILD_STAGES_H_
#define CMAPS_PIPELINE_BUILD_STAGES_H_

#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "cmaps/base/progress.h"
#include "cmaps/pipeline/build_pipeline.h"

namespace cmaps {

struct BuildStage {
  absl::string_view name;
  bool shardable;
};

// The stages above, in the order they must run.
std::span<const BuildStage> BuildStages();

// Shard `index` of `count` takes the index-th of `count` consecutive, equal blocks of the
// stage's units ([U index / count, U (index + 1) / count) of U units): the edges of
// initial_maps are sorted by source shape, so a shard reads the spectra of about
// U / count sources and their neighbours, not of every shape.
struct BuildShard {
  int index = 0;
  int count = 1;
};

// "K/N" with 0 <= K < N <= 100000; InvalidArgument otherwise.
absl::StatusOr<BuildShard> ParseBuildShard(absl::string_view text);

struct StagedBuildInput {
  std::vector<std::filesystem::path> files;  // the meshes, in collection order
  BuildOptions options;
  std::filesystem::path work_dir;
  std::filesystem::path out;  // the snapshot `assemble` writes
};

struct StageReport {
  std::string stage;
  int units = 0;          // of the whole stage
  int shard_units = 0;    // of this shard
  int computed = 0;       // computed by this run
  int resumed = 0;        // found whole in the work directory
  bool skipped = false;   // already complete, not run (RunAllBuildStages)
  bool complete = false;  // every unit of the stage has its record now
  double seconds = 0.0;
  std::vector<std::string> lines;  // for the user: skipped inputs, notes, reports
  std::string BriefReport() const;
};

// Runs one shard of one stage. The work directory is created on first use and bound to
// the inputs and options (FailedPrecondition when it holds another build's records);
// FailedPrecondition also when an earlier stage is not complete (naming the first
// missing unit). Other failures are those of BuildCollection for the same unit.
absl::Status RunBuildStage(const StagedBuildInput& input, absl::string_view stage,
                           BuildShard shard, ProgressSink& progress, StageReport* report);

// Every stage in order, as one shard each, skipping the complete ones: the build of
// BuildCollection, resumable.
absl::StatusOr<std::vector<StageReport>> RunAllBuildStages(const StagedBuildInput& input,
                                                           ProgressSink& progress);

}  // namespace cmaps

#endif  // CMAPS_PIPELINE_BUILD_STAGES_H_
