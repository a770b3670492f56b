// The command table and what every command shares: flag parsing, --help, required
// flags, usage errors and failures.
#include "commands.h"

#include <cstdio>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"

namespace cmaps::cli {
namespace {

const std::vector<Command>& Table() {
  static const std::vector<Command>* const kTable = new std::vector<Command>{
      {"build",
       "build the consistent-map network of a collection of meshes",
       kBuildHelp,
       {{"shapes", true, true},
        {"out", true},
        {"initial-maps", true},
        {"refine-with-matcher", false},
        {"match-extremities", false},
        {"samples", true},
        {"metric", true},
        {"max-bases", true},
        {"skip-invalid", false},
        {"summary", true},
        {"quiet", false},
        {"work-dir", true},
        {"stage", true},
        {"shard", true},
        {"shards", true},
        {"list-stages", false}},
       {},  // --shapes and --out, unless --list-stages or --stage: see RunBuild
       RunBuild},
      {"demo",
       "generate the built-in default collection and run the pipeline on it",
       kDemoHelp,
       {{"dir", true},
        {"shapes", true},
        {"seed", true},
        {"samples", true},
        {"dense", false},
        {"quiet", false}},
       {},
       RunDemo},
      {"export",
       "write the maps of a built network (or its initial maps) as CSV",
       kExportHelp,
       {{"network", true},
        {"level", true},
        {"initial", false},
        {"pairs", true},
        {"out", true}},
       {{"network"}, {"out"}},
       RunExport},
      {"stats",
       "cycle-consistency and neighbour-preservation statistics of a network",
       kStatsHelp,
       {{"network", true}, {"json", false}},
       {{"network"}},
       RunStats},
      {"lookup",
       "map points from one shape to another, with their routes",
       kLookupHelp,
       {{"network", true},
        {"source", true},
        {"target", true},
        {"vertex", true, true},
        {"sample", true, true}},
       {{"network"}, {"source"}, {"target"}, {"vertex", "sample"}},
       RunLookup},
      {"transfer",
       "carry a per-vertex attribute (colours, UVs, values) to another shape",
       kTransferHelp,
       {{"network", true},
        {"source", true},
        {"target", true},
        {"attribute", true},
        {"kind", true},
        {"out", true},
        {"picture", true}},
       {{"network"}, {"source"}, {"target"}, {"attribute"}, {"out"}},
       RunTransfer},
  };
  return *kTable;
}

// "--a", or "one of --a, --b".
std::string Required(const std::vector<std::string>& group) {
  const std::string flags = absl::StrJoin(group, ", --");
  return group.size() == 1 ? absl::StrCat("--", flags, " is required")
                           : absl::StrCat("one of --", flags, " is required");
}

}  // namespace

std::span<const Command> Commands() { return Table(); }

const Command* FindCommand(absl::string_view name) {
  for (const Command& command : Table()) {
    if (command.name == name) return &command;
  }
  return nullptr;
}

int RunCommand(const Command& command, const std::vector<std::string>& args) {
  std::vector<FlagSpec> specs = command.flags;
  specs.push_back({"help", false});
  const absl::StatusOr<ParsedFlags> flags = ParseFlags(args, specs);
  if (!flags.ok()) return UsageError(command, flags.status().message());
  if (flags->Has("help")) {
    std::fwrite(command.help.data(), 1, command.help.size(), stdout);
    return kExitOk;
  }
  for (const std::vector<std::string>& group : command.required) {
    bool given = false;
    for (const std::string& flag : group) given = given || flags->Has(flag);
    if (!given) return UsageError(command, Required(group));
  }
  return command.run(command, *flags);
}

std::string Usage() {
  std::string usage = "usage: cmaps <command> [flags]\n\ncommands:\n";
  for (const Command& command : Table()) {
    absl::StrAppendFormat(&usage, "  %-9s%s\n", command.name, command.summary);
  }
  absl::StrAppendFormat(&usage, "  %-9s%s\n", "help",
                        "show this text; `cmaps <command> --help` shows a command's "
                        "flags");
  absl::StrAppend(&usage,
                  "\n`cmaps --server HOST:PORT <command> ...` runs build, export, stats, "
                  "lookup and\ntransfer against a cmaps-server; `cmaps --server "
                  "HOST:PORT help` lists them.\n");
  return usage;
}

int UsageError(const Command& command, absl::string_view message) {
  absl::FPrintF(stderr, "cmaps %s: %s\n\n%s", command.name, message, command.help);
  return kExitUsage;
}

int Failure(const Command& command, absl::string_view message) {
  absl::FPrintF(stderr, "cmaps %s: error: %s\n", command.name, message);
  return kExitFailure;
}

}  // namespace cmaps::cli
