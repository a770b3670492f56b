#include "eval/internal/text_file.h"

#include <cstdio>
#include <fstream>
#include <system_error>

#include "absl/strings/ascii.h"
#include "absl/strings/escaping.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "cmaps/base/atomic_file.h"
#include "cmaps/base/file_error.h"
#include "cmaps/base/input_file.h"

namespace cmaps::eval_internal {

absl::StatusOr<std::string> ReadTextFile(const std::filesystem::path& path) {
  // A FIFO or a device is refused by the open itself (base/input_file.h).
  return ReadInputFile(path, path.string(), kMaxTextFileBytes);
}

absl::StatusOr<std::vector<long long>> ParseIntegerLines(
    absl::string_view text, const std::filesystem::path& path) {
  std::vector<long long> values;
  int first_blank_line = 0;  // 1-based line of a blank line not yet followed by a value
  int line_number = 0;
  size_t begin = 0;
  while (begin < text.size()) {
    size_t end = text.find('\n', begin);
    if (end == absl::string_view::npos) end = text.size();
    const absl::string_view line =
        absl::StripAsciiWhitespace(text.substr(begin, end - begin));
    begin = end + 1;
    ++line_number;
    if (line.empty()) {
      if (first_blank_line == 0) first_blank_line = line_number;
      continue;
    }
    if (first_blank_line != 0) {
      return absl::InvalidArgumentError(
          absl::StrCat(path.string(), ":", first_blank_line,
                       ": blank line between entries (line k is template point k)"));
    }
    long long value = 0;
    if (!absl::SimpleAtoi(line, &value)) {
      return absl::InvalidArgumentError(absl::StrCat(
          path.string(), ":", line_number, ": expected one integer, got \"",
          absl::CEscape(line.substr(0, 40)), line.size() > 40 ? "...\"" : "\""));
    }
    values.push_back(value);
  }
  return values;
}

absl::StatusOr<std::vector<long long>> ReadIntegerFile(const std::filesystem::path& path,
                                                       int num_vertices) {
  if (num_vertices < 1) {
    return absl::InvalidArgumentError(
        absl::StrCat("reading ", path.string(), ": num_vertices must be positive, got ",
                     num_vertices));
  }
  absl::StatusOr<std::string> text = ReadTextFile(path);
  if (!text.ok()) return text.status();
  return ParseIntegerLines(*text, path);
}

absl::Status WriteTextFileAtomically(const std::filesystem::path& path,
                                     absl::string_view contents) {
  return WriteFileAtomically(path, std::string_view(contents.data(), contents.size()));
}

}  // namespace cmaps::eval_internal
