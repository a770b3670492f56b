// `cmaps build --work-dir DIR [--stage NAME [--shard K/N | --shards N]]` and
// `cmaps build --list-stages`: the build as stages over a work directory
// (pipeline/build_stages.h), resumable, and sharded as a Kubernetes Indexed Job runs it
// (docs/SCALE.md). build_command.cc hands such command lines over.
#ifndef CMAPS_CLIENT_BUILD_STAGES_COMMAND_H_
#define CMAPS_CLIENT_BUILD_STAGES_COMMAND_H_

#include <filesystem>
#include <vector>

#include "command_line.h"
#include "commands.h"

namespace cmaps {
struct BuildOptions;
}  // namespace cmaps

namespace cmaps::cli {

// True when the command line asks for a staged build (--work-dir or --stage).
bool IsStagedBuild(const ParsedFlags& flags);

// Prints one line per stage, in order: "<name> <shardable|whole>".
int ListBuildStages();

// Runs one stage's shard (--stage), or every stage not yet complete (no --stage, then
// --out is required). --shards N takes the shard index from the environment variable
// JOB_COMPLETION_INDEX, as a Kubernetes Indexed Job sets it.
int RunStagedBuild(const Command& command, const ParsedFlags& flags,
                   const BuildOptions& options,
                   const std::vector<std::filesystem::path>& files);

}  // namespace cmaps::cli

#endif  // CMAPS_CLIENT_BUILD_STAGES_COMMAND_H_
