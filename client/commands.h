// The subcommands of the `cmaps` tool, as one table that main.cc dispatches from and
// that prints the help. Each command returns the process exit status:
// 0 success, 1 failure (bad input, failed work), 2 usage error.
#ifndef CMAPS_CLIENT_COMMANDS_H_
#define CMAPS_CLIENT_COMMANDS_H_

#include <span>
#include <string>
#include <vector>

#include "absl/strings/string_view.h"
#include "command_line.h"

namespace cmaps {
struct BuiltCollection;
struct QualityReport;
}  // namespace cmaps

namespace cmaps::cli {

inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;
inline constexpr int kExitUsage = 2;

struct Command;

// Runs a command once its flags parsed and its required flags are present.
using RunFunction = int (*)(const Command& command, const ParsedFlags& flags);

struct Command {
  absl::string_view name;
  absl::string_view summary;    // one line, in `cmaps help`
  absl::string_view help;       // `cmaps <name> --help`: usage and every flag
  std::vector<FlagSpec> flags;  // --help is accepted by every command besides these
  // Each group: at least one of its flags must be given (most groups hold one flag).
  std::vector<std::vector<std::string>> required;
  RunFunction run;
};

// Every command, in the order `cmaps help` lists them.
std::span<const Command> Commands();
// nullptr when there is no command of that name.
const Command* FindCommand(absl::string_view name);

// Parses `args` against the command's flags; --help prints its help to stdout (exit 0);
// an unknown flag or a missing required one is a usage error; otherwise runs it.
int RunCommand(const Command& command, const std::vector<std::string>& args);

// `cmaps help`: the commands with their summaries.
std::string Usage();

// Prints "cmaps <command>: <message>", a blank line and the command's help to stderr;
// returns kExitUsage.
int UsageError(const Command& command, absl::string_view message);

// Prints "cmaps <command>: error: <message>" to stderr; returns kExitFailure.
int Failure(const Command& command, absl::string_view message);

// The commands' run functions and help texts (one file per command).
int RunBuild(const Command& command, const ParsedFlags& flags);
int RunDemo(const Command& command, const ParsedFlags& flags);
int RunExport(const Command& command, const ParsedFlags& flags);
int RunStats(const Command& command, const ParsedFlags& flags);
int RunLookup(const Command& command, const ParsedFlags& flags);
int RunTransfer(const Command& command, const ParsedFlags& flags);
extern const char kBuildHelp[];
extern const char kDemoHelp[];
extern const char kExportHelp[];
extern const char kStatsHelp[];
extern const char kLookupHelp[];
extern const char kTransferHelp[];

// The Table 1 style table of `cmaps stats` (also printed by the demo).
std::string QualityTable(const BuiltCollection& collection, const QualityReport& quality);

}  // namespace cmaps::cli

#endif  // CMAPS_CLIENT_COMMANDS_H_
