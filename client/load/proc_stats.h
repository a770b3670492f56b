// CPU time and peak memory of a local process, from /proc (Linux).
#ifndef CMAPS_CLIENT_LOAD_PROC_STATS_H_
#define CMAPS_CLIENT_LOAD_PROC_STATS_H_

#include <sys/types.h>

#include "absl/status/statusor.h"

namespace cmaps::load {

// User + system CPU seconds of `pid` so far (/proc/<pid>/stat, fields 14 and 15).
absl::StatusOr<double> ProcessCpuSeconds(pid_t pid);

// Peak resident set (VmHWM of /proc/<pid>/status), in kB.
absl::StatusOr<long> ProcessPeakRssKb(pid_t pid);

}  // namespace cmaps::load

#endif  // CMAPS_CLIENT_LOAD_PROC_STATS_H_
