#include "build_stages_command.h"

#include <cstdio>
#include <cstdlib>

#include "absl/strings/str_cat.h"
#include "cmaps/pipeline/build_stages.h"
#include "stderr_progress.h"

namespace cmaps::cli {
namespace {

// --shard K/N, or --shards N with K from JOB_COMPLETION_INDEX; 0/1 when neither.
absl::StatusOr<BuildShard> ReadShard(const ParsedFlags& flags) {
  const std::optional<std::string> shard = flags.Get("shard");
  const std::optional<std::string> shards = flags.Get("shards");
  if (shard && shards) {
    return absl::InvalidArgumentError("give --shard K/N or --shards N, not both");
  }
  if (shard) return ParseBuildShard(*shard);
  if (!shards) return BuildShard{};
  const char* index = std::getenv("JOB_COMPLETION_INDEX");
  if (index == nullptr) {
    return absl::InvalidArgumentError(
        "--shards N takes the shard index from JOB_COMPLETION_INDEX, which is not set");
  }
  return ParseBuildShard(absl::StrCat(index, "/", *shards));
}

void PrintReport(const StageReport& report) {
  for (const std::string& line : report.lines) std::printf("%s\n", line.c_str());
  std::printf("%s\n", report.BriefReport().c_str());
}

}  // namespace

bool IsStagedBuild(const ParsedFlags& flags) {
  return flags.Has("work-dir") || flags.Has("stage");
}

int ListBuildStages() {
  for (const BuildStage& stage : BuildStages()) {
    std::printf("%.*s %s\n", static_cast<int>(stage.name.size()), stage.name.data(),
                stage.shardable ? "shardable" : "whole");
  }
  return kExitOk;
}

int RunStagedBuild(const Command& command, const ParsedFlags& flags,
                   const BuildOptions& options,
                   const std::vector<std::filesystem::path>& files) {
  if (!flags.Has("work-dir")) return UsageError(command, "--stage needs --work-dir");
  if (flags.Has("summary")) {
    return UsageError(command, "--summary is not written by a staged build (--work-dir)");
  }
  const std::optional<std::string> stage = flags.Get("stage");
  if ((flags.Has("shard") || flags.Has("shards")) && !stage) {
    return UsageError(command, "--shard and --shards need --stage");
  }
  const absl::StatusOr<BuildShard> shard = ReadShard(flags);
  if (!shard.ok()) return UsageError(command, shard.status().message());
  StagedBuildInput input;
  input.files = files;
  input.options = options;
  input.work_dir = *flags.Get("work-dir");
  const std::optional<std::string> out = flags.Get("out");
  if (out) input.out = *out;
  if ((!stage || *stage == "assemble") && !out) {
    return UsageError(command, "the assemble stage needs --out");
  }
  StderrProgress progress(flags.Has("quiet"));
  if (stage) {
    StageReport report;
    const absl::Status status = RunBuildStage(input, *stage, *shard, progress, &report);
    if (absl::IsInvalidArgument(status) && status.message().find("no build stage") == 0) {
      return UsageError(command, status.message());
    }
    if (!status.ok()) return Failure(command, status.message());
    PrintReport(report);
    if (*stage == "assemble") std::printf("wrote %s\n", out->c_str());
    return kExitOk;
  }
  const absl::StatusOr<std::vector<StageReport>> reports =
      RunAllBuildStages(input, progress);
  if (!reports.ok()) return Failure(command, reports.status().message());
  for (const StageReport& report : *reports) PrintReport(report);
  std::printf("wrote %s\n", out->c_str());
  return kExitOk;
}

}  // namespace cmaps::cli
