// `cmaps`: the command-line client. Subcommands run the core library in-process.
#include <cstdio>
#include <string>
#include <vector>

#include "commands.h"

namespace {

constexpr char kUsage[] = R"(usage: cmaps <command> [flags]

commands:
  build   build the consistent-map network of a collection of meshes
  demo    generate the built-in default collection and run the pipeline on it
  export  write the maps of a built network (or its initial maps) as CSV
  stats   cycle-consistency and neighbour-preservation statistics of a network
  lookup  map points from one shape to another, with their routes
  help    show this text; `cmaps <command> --help` shows a command's flags
)";

}  // namespace

int main(int argc, char** argv) {
  using namespace cmaps::cli;
  if (argc < 2) {
    std::fputs(kUsage, stderr);
    return kExitUsage;
  }
  const std::string command = argv[1];
  const std::vector<std::string> args(argv + 2, argv + argc);
  if (command == "build") return RunBuild(args);
  if (command == "demo") return RunDemo(args);
  if (command == "export") return RunExport(args);
  if (command == "stats") return RunStats(args);
  if (command == "lookup") return RunLookup(args);
  if (command == "help" || command == "--help" || command == "-h") {
    std::fputs(kUsage, stdout);
    return kExitOk;
  }
  std::fprintf(stderr, "cmaps: unknown command '%s'\n\n%s", command.c_str(), kUsage);
  return kExitUsage;
}
