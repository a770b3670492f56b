// A small parser for `cmaps <command> --flag value...` command lines. Flags are
// declared per command so a typo is an error, not silently ignored.
#ifndef CMAPS_CLIENT_COMMAND_LINE_H_
#define CMAPS_CLIENT_COMMAND_LINE_H_

#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "absl/status/statusor.h"

namespace cmaps::cli {

struct FlagSpec {
  std::string name;       // without the leading "--"
  bool takes_values;      // false: a switch
  bool multiple = false;  // true: takes every following non-flag word (e.g. --shapes a b)
};

class ParsedFlags {
 public:
  bool Has(const std::string& name) const { return values_.count(name) > 0; }
  // The flag's single value, or nullopt when absent.
  std::optional<std::string> Get(const std::string& name) const;
  const std::vector<std::string>& GetAll(const std::string& name) const;
  absl::StatusOr<int> GetInt(const std::string& name, int fallback, int min,
                             int max) const;
  absl::StatusOr<double> GetDouble(const std::string& name, double fallback, double min,
                                   double max) const;

 private:
  friend absl::StatusOr<ParsedFlags> ParseFlags(const std::vector<std::string>&,
                                                const std::vector<FlagSpec>&);
  std::map<std::string, std::vector<std::string>> values_;
};

// Fails on an unknown flag, a missing value and a repeated single-valued flag.
absl::StatusOr<ParsedFlags> ParseFlags(const std::vector<std::string>& args,
                                       const std::vector<FlagSpec>& specs);

}  // namespace cmaps::cli

#endif  // CMAPS_CLIENT_COMMAND_LINE_H_
