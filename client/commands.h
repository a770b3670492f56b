// The subcommands of the `cmaps` tool. Each returns the process exit status:
// 0 success, 1 failure (bad input, failed work), 2 usage error.
#ifndef CMAPS_CLIENT_COMMANDS_H_
#define CMAPS_CLIENT_COMMANDS_H_

#include <string>
#include <vector>

#include "absl/strings/string_view.h"

namespace cmaps {
struct BuiltCollection;
struct QualityReport;
}  // namespace cmaps

namespace cmaps::cli {

inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;
inline constexpr int kExitUsage = 2;

int RunBuild(const std::vector<std::string>& args);
int RunDemo(const std::vector<std::string>& args);
int RunExport(const std::vector<std::string>& args);
int RunStats(const std::vector<std::string>& args);
int RunLookup(const std::vector<std::string>& args);

extern const char kBuildHelp[];
extern const char kDemoHelp[];
extern const char kExportHelp[];
extern const char kStatsHelp[];
extern const char kLookupHelp[];

// The Table 1 style table of `cmaps stats` (also printed by the demo).
std::string QualityTable(const BuiltCollection& collection, const QualityReport& quality);

// Prints "cmaps <command>: <message>", a blank line and the command's help to stderr;
// returns kExitUsage.
int UsageError(const char* command, const std::string& message, const char* help);

// Prints "cmaps <command>: error: <message>" to stderr; returns kExitFailure.
int Failure(const char* command, absl::string_view message);

}  // namespace cmaps::cli

#endif  // CMAPS_CLIENT_COMMANDS_H_
