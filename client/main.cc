// `cmaps`: the command-line client. Subcommands run the core library in-process; the
// table in commands.cc lists them.
#include <cstdio>
#include <string>
#include <vector>

#include "absl/strings/str_format.h"
#include "cmaps/base/atomic_file.h"
#include "commands.h"
#include "remote/remote_main.h"

int main(int argc, char** argv) {
  // SIGINT / SIGTERM during a write remove the half-written temporary file.
  cmaps::RemoveTemporaryFilesOnSignal();
  // `cmaps --server ADDR <command> ...`: the remote commands, over cmaps.v1.
  if (std::vector<std::string> all(argv + 1, argv + argc);
      cmaps::cli::remote::IsRemoteCommandLine(all)) {
    return cmaps::cli::remote::RunRemote(all);
  }
  if (argc < 2) {
    std::fputs(cmaps::cli::Usage().c_str(), stderr);
    return cmaps::cli::kExitUsage;
  }
  const std::string name = argv[1];
  if (const cmaps::cli::Command* command = cmaps::cli::FindCommand(name)) {
    return cmaps::cli::RunCommand(*command,
                                  std::vector<std::string>(argv + 2, argv + argc));
  }
  if (name == "help" || name == "--help" || name == "-h") {
    std::fputs(cmaps::cli::Usage().c_str(), stdout);
    return cmaps::cli::kExitOk;
  }
  absl::FPrintF(stderr, "cmaps: unknown command '%s'\n\n%s", name, cmaps::cli::Usage());
  return cmaps::cli::kExitUsage;
}
