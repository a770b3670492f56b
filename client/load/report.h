// The report of a run: one table row per scenario on stdout, and the same figures as a
// JSON document (--json FILE).
#ifndef CMAPS_CLIENT_LOAD_REPORT_H_
#define CMAPS_CLIENT_LOAD_REPORT_H_

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "driver.h"
#include "load_options.h"
#include "scenario_stats.h"

namespace cmaps::load {

struct Report {
  std::vector<ScenarioTotals> scenarios;
  RunResult run;
  int64_t maps_verified = 0;  // digests checked after the run (--verify)
  bool verified = false;
  uint64_t errors() const;  // of every scenario, plus a failed swap or drain
};

void PrintTable(const Report& report, std::FILE* out);
std::string ReportJson(const Report& report, const LoadOptions& options);
absl::Status WriteJson(const Report& report, const LoadOptions& options,
                       const std::filesystem::path& path);

}  // namespace cmaps::load

#endif  // CMAPS_CLIENT_LOAD_REPORT_H_
