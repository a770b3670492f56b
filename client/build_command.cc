// `cmaps build`: the whole pipeline from meshes to a snapshot file.
#include <cstdio>
#include <filesystem>
#include <optional>
#include <span>
#include <vector>

#include "absl/strings/str_cat.h"
#include "build_stages_command.h"
#include "cmaps/base/atomic_file.h"
#include "cmaps/base/output_paths.h"
#include "cmaps/base/status_macros.h"
#include "cmaps/pipeline/build_pipeline.h"
#include "cmaps/pipeline/shape_files.h"
#include "cmaps/pipeline/snapshot_conversion.h"
#include "cmaps/pipeline/summary_json.h"
#include "cmaps/store/snapshot_file.h"
#include "command_line.h"
#include "commands.h"
#include "stderr_progress.h"

namespace cmaps::cli {

const char kBuildHelp[] =
    R"(usage: cmaps build --shapes DIR|FILE... --out FILE [options]
       cmaps build --shapes DIR|FILE... [options] --work-dir DIR [--out FILE]
                   [--stage NAME [--shard K/N | --shards N]]
       cmaps build --list-stages

Builds the consistent-map network of a shape collection and writes it to FILE.

  --shapes DIR|FILE...   meshes (.off .obj .ply .stl); a folder gives all its meshes
  --out FILE             snapshot to write (written atomically; nothing on failure)
  --initial-maps FILE    the user's initial maps, CSV with header
                         source_shape,target_shape,source_vertex,target_vertex[,weight]
                         (0-based vertex ids of the input meshes)
  --refine-with-matcher  with --initial-maps: the maps guide the built-in matcher
                         (cleaned, as landmarks of its functional maps) instead of
                         being the initial maps themselves. For few, noisy or partly
                         mirrored correspondences between meshes of one kind of body;
                         not for different bodies, where the matcher fails (see
                         docs/INPUT.md). Not with --work-dir yet
  --match-extremities    without --initial-maps: for different bodies of one kind
                         (animals of several species, hands of several people).
                         The matcher also runs guided by the shapes' matched
                         extremities (tips of limbs), and each pair keeps the
                         candidate map that its cycles with the other shapes agree
                         with (docs/INPUT.md). About 3x the matching time. Not with
                         --work-dir yet
  --samples N            samples per shape, M (default 512); a shape whose main
                         component has fewer vertices gets one sample per vertex,
                         and a note names it
  --metric geodesic|euclidean
                         geodesic for organic shapes (default), euclidean for man-made
  --max-bases N          at most N base shapes (default 3)
  --skip-invalid         leave malformed shapes out and list them, instead of failing
  --summary FILE         write a JSON summary: stage_seconds, base_shapes, quality
  --quiet                no progress display on stderr
  --work-dir DIR         build in stages over DIR, keeping each unit's checksummed
                         result: an interrupted build run again resumes where it
                         stopped, and gives the same snapshot
  --stage NAME           run only this stage (with --work-dir; see --list-stages)
  --shard K/N            run shard K of N of the stage (its K-th of N equal blocks)
  --shards N             the same, K from JOB_COMPLETION_INDEX (Kubernetes Indexed Job)
  --list-stages          print the stages in order: "<name> <shardable|whole>"

--out and --summary are checked before any work: each one's folder exists and takes a
new file, neither is a folder, device or FIFO, they differ, and neither is one of the
inputs (compared as files, so links and hard links count). A symbolic link is followed
and the file it points to is replaced. The summary is written just before the
snapshot, which comes last: a failed build writes neither (docs/INPUT.md).

Without --initial-maps the built-in matcher computes the initial maps from the meshes
alone (WKS descriptors, an orientation-aware term and ZoomOut; initial/initial_maps.h).
Exit status: 0 success, 1 bad input or failed work, 2 usage error.
)";

namespace {

// Fills `options` from the flags; an error is a usage error.
absl::Status ReadOptions(const ParsedFlags& flags, BuildOptions* options) {
  const absl::StatusOr<int> samples = flags.GetInt("samples", 512, 2, 8192);
  if (!samples.ok()) return samples.status();
  options->preprocess.num_samples = *samples;
  const absl::StatusOr<int> max_bases =
      flags.GetInt("max-bases", ConsistentMapsOptions().max_bases, 1, 1000);
  if (!max_bases.ok()) return max_bases.status();
  options->maps.max_bases = *max_bases;
  const std::string metric = flags.Get("metric").value_or("geodesic");
  if (metric == "geodesic") {
    options->preprocess.metric = Metric::kGeodesic;
  } else if (metric == "euclidean") {
    options->preprocess.metric = Metric::kEuclidean;
  } else {
    return absl::InvalidArgumentError(
        absl::StrCat("--metric must be geodesic or euclidean, got '", metric, "'"));
  }
  options->skip_invalid = flags.Has("skip-invalid");
  if (const std::optional<std::string> csv = flags.Get("initial-maps")) {
    options->initial_maps_csv = *csv;
  }
  options->refine_with_matcher = flags.Has("refine-with-matcher");
  if (options->refine_with_matcher && !options->initial_maps_csv) {
    return absl::InvalidArgumentError("--refine-with-matcher needs --initial-maps");
  }
  options->initial.match_extremities = flags.Has("match-extremities");
  if (options->initial.match_extremities && options->initial_maps_csv) {
    return absl::InvalidArgumentError(
        "--match-extremities is for the built-in matcher: not with --initial-maps");
  }
  if (options->initial.match_extremities && flags.Has("work-dir")) {
    return absl::InvalidArgumentError(
        "--match-extremities is not supported with --work-dir yet: build in one "
        "process (without --work-dir)");
  }
  if (options->refine_with_matcher && flags.Has("work-dir")) {
    return absl::InvalidArgumentError(
        "--refine-with-matcher is not supported with --work-dir yet: build in one "
        "process (without --work-dir)");
  }
  return absl::OkStatus();
}

// --out and --summary against each other and against every input file.
absl::Status CheckBuildPaths(const ParsedFlags& flags,
                             std::span<const std::filesystem::path> files) {
  std::vector<NamedPath> outputs = {{"--out", *flags.Get("out")}};
  if (const std::optional<std::string> summary = flags.Get("summary")) {
    outputs.push_back({"--summary", *summary});
  }
  std::vector<NamedPath> inputs;
  for (const std::filesystem::path& file : files) inputs.push_back({"--shapes", file});
  if (const std::optional<std::string> csv = flags.Get("initial-maps")) {
    inputs.push_back({"--initial-maps", *csv});
  }
  return CheckOutputPaths(outputs, inputs);
}

// The summary is staged first and committed just before the snapshot, which comes
// last: nothing can fail after the snapshot's commit, and a failure before it leaves
// both files as they were.
absl::Status WriteOutputs(const ParsedFlags& flags, const BuiltCollection& collection,
                          const BuildSummary& summary) {
  const std::string out = *flags.Get("out");
  const std::optional<std::string> summary_path = flags.Get("summary");
  std::optional<std::filesystem::path> staged_summary;
  if (summary_path) {
    CMAPS_ASSIGN_OR_RETURN(
        staged_summary, StageFile(*summary_path, BuildSummaryJson(summary, collection)));
  }
  absl::StatusOr<std::filesystem::path> staged_snapshot =
      StageFile(out, ToSnapshot(collection).Serialize());
  if (!staged_snapshot.ok()) {
    if (staged_summary) DiscardTemporaryFile(*staged_summary);
    return staged_snapshot.status();
  }
  if (staged_summary) {
    if (absl::Status s = CommitTemporaryFile(*staged_summary, *summary_path); !s.ok()) {
      DiscardTemporaryFile(*staged_snapshot);
      return s;
    }
  }
  return CommitTemporaryFile(*staged_snapshot, out);
}

}  // namespace

int RunBuild(const Command& command, const ParsedFlags& flags) {
  if (flags.Has("list-stages")) return ListBuildStages();
  if (!flags.Has("shapes")) return UsageError(command, "--shapes is required");
  if (!flags.Has("out") && !flags.Has("stage")) {
    return UsageError(command, "--out is required");
  }
  BuildOptions options;
  if (const absl::Status status = ReadOptions(flags, &options); !status.ok()) {
    return UsageError(command, status.message());
  }

  const absl::StatusOr<std::vector<std::filesystem::path>> files =
      ExpandShapePaths(flags.GetAll("shapes"));
  if (!files.ok()) return Failure(command, files.status().message());
  if (flags.Has("out")) {
    if (absl::Status paths = CheckBuildPaths(flags, *files); !paths.ok()) {
      return Failure(command, paths.message());
    }
  }
  if (IsStagedBuild(flags)) return RunStagedBuild(command, flags, options, *files);
  StderrProgress progress(flags.Has("quiet"));
  BuildSummary summary;
  const absl::StatusOr<BuiltCollection> collection =
      BuildCollection(*files, options, progress, &summary);
  if (!collection.ok()) return Failure(command, collection.status().message());
  for (const SkippedInput& skipped : summary.skipped) {
    std::printf("skipped %s: %s\n", skipped.file.c_str(), skipped.reason.c_str());
  }
  for (const std::string& note : summary.input_notes)
    std::printf("note: %s\n", note.c_str());

  if (const absl::Status written = WriteOutputs(flags, *collection, summary);
      !written.ok()) {
    return Failure(command, written.message());
  }
  std::printf("%s\n", summary.BriefReport().c_str());
  std::printf("%s\n", summary.maps.BriefReport().c_str());
  std::printf("wrote %s\n", flags.Get("out")->c_str());
  return kExitOk;
}

}  // namespace cmaps::cli
