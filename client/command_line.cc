#include "command_line.h"

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"

namespace cmaps::cli {

std::optional<std::string> ParsedFlags::Get(const std::string& name) const {
  const auto it = values_.find(name);
  if (it == values_.end() || it->second.empty()) return std::nullopt;
  return it->second.front();
}

const std::vector<std::string>& ParsedFlags::GetAll(const std::string& name) const {
  static const std::vector<std::string> kNone;
  const auto it = values_.find(name);
  return it == values_.end() ? kNone : it->second;
}

absl::StatusOr<int> ParsedFlags::GetInt(const std::string& name, int fallback, int min,
                                        int max) const {
  const std::optional<std::string> text = Get(name);
  if (!text) return fallback;
  int value = 0;
  if (!absl::SimpleAtoi(*text, &value) || value < min || value > max) {
    return absl::InvalidArgumentError(absl::StrCat(
        "--", name, " must be an integer in [", min, ", ", max, "], got '", *text, "'"));
  }
  return value;
}

absl::StatusOr<double> ParsedFlags::GetDouble(const std::string& name, double fallback,
                                              double min, double max) const {
  const std::optional<std::string> text = Get(name);
  if (!text) return fallback;
  double value = 0;
  if (!absl::SimpleAtod(*text, &value) || !(value >= min && value <= max)) {
    return absl::InvalidArgumentError(absl::StrCat(
        "--", name, " must be a number in [", min, ", ", max, "], got '", *text, "'"));
  }
  return value;
}

absl::StatusOr<ParsedFlags> ParseFlags(const std::vector<std::string>& args,
                                       const std::vector<FlagSpec>& specs) {
  ParsedFlags parsed;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& arg = args[i];
    if (arg.rfind("--", 0) != 0) {
      return absl::InvalidArgumentError(absl::StrCat("unexpected argument '", arg, "'"));
    }
    std::string name = arg.substr(2);
    std::optional<std::string> inline_value;
    if (const size_t eq = name.find('='); eq != std::string::npos) {
      inline_value = name.substr(eq + 1);
      name = name.substr(0, eq);
    }
    const FlagSpec* spec = nullptr;
    for (const FlagSpec& candidate : specs) {
      if (candidate.name == name) spec = &candidate;
    }
    if (spec == nullptr)
      return absl::InvalidArgumentError(absl::StrCat("unknown flag --", name));
    if (parsed.values_.count(name) > 0 && !spec->multiple) {
      return absl::InvalidArgumentError(absl::StrCat("--", name, " given twice"));
    }
    std::vector<std::string>& values = parsed.values_[name];
    if (!spec->takes_values) {
      if (inline_value) {
        return absl::InvalidArgumentError(absl::StrCat("--", name, " takes no value"));
      }
      continue;
    }
    if (inline_value) {
      values.push_back(*inline_value);
    }
    while (i + 1 < args.size() && args[i + 1].rfind("--", 0) != 0 &&
           (spec->multiple || values.empty())) {
      values.push_back(args[++i]);
    }
    if (values.empty()) {
      return absl::InvalidArgumentError(absl::StrCat("--", name, " needs a value"));
    }
  }
  return parsed;
}

}  // namespace cmaps::cli
