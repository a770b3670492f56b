#include "proc_stats.h"

#include <unistd.h>

#include <fstream>
#include <sstream>
#include <string>

#include "absl/strings/str_cat.h"

namespace cmaps::load {

absl::StatusOr<double> ProcessCpuSeconds(pid_t pid) {
  const std::string path = absl::StrCat("/proc/", pid, "/stat");
  std::ifstream in(path);
  std::string line;
  if (!std::getline(in, line))
    return absl::NotFoundError(absl::StrCat("cannot read ", path));
  // The command name (field 2) is in parentheses and may hold spaces: skip past ')'.
  const size_t close = line.rfind(')');
  if (close == std::string::npos)
    return absl::DataLossError(absl::StrCat(path, ": no ')'"));
  std::istringstream fields(line.substr(close + 2));
  std::string field;
  double utime = 0, stime = 0;
  for (int k = 3; k <= 15 && fields >> field; ++k) {
    if (k == 14) utime = std::stod(field);
    if (k == 15) stime = std::stod(field);
  }
  return (utime + stime) / static_cast<double>(sysconf(_SC_CLK_TCK));
}

absl::StatusOr<long> ProcessPeakRssKb(pid_t pid) {
  const std::string path = absl::StrCat("/proc/", pid, "/status");
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("VmHWM:", 0) == 0) return std::stol(line.substr(6));
  }
  return absl::NotFoundError(absl::StrCat(path, ": no VmHWM"));
}

}  // namespace cmaps::load
