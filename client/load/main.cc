// cmaps-load: a load generator and correctness check for cmaps-server, on loopback
// only. `cmaps-load --help` lists the flags; docs/RESULTS.md ("Service load") the
// figures it measured.
#include <cstdio>
#include <string>
#include <vector>

#include "absl/synchronization/mutex.h"
#include "load_options.h"
#include "load_run.h"

int main(int argc, char** argv) {
  // Debian's Abseil is built with Mutex deadlock detection on: every lock of gRPC's
  // mutexes then updates a lock graph (GraphCycles, ~4% of a server's profile).
  absl::SetMutexDeadlockDetectionMode(absl::OnDeadlockCycle::kIgnore);
  const std::vector<std::string> args(argv + 1, argv + argc);
  bool help = false;
  const absl::StatusOr<cmaps::load::LoadOptions> options =
      cmaps::load::ParseLoadOptions(args, &help);
  if (help) {
    std::fputs(cmaps::load::kLoadUsage, stdout);
    return 0;
  }
  if (!options.ok()) {
    std::fprintf(stderr, "cmaps-load: %s\n(see cmaps-load --help)\n",
                 std::string(options.status().message()).c_str());
    return 2;
  }
  return cmaps::load::RunLoad(*options);
}
