#include "cmaps/base/line_reader.h"

#include "absl/status/status.h"
#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"

namespace cmaps {

LineReader::LineReader(std::istream& in, int max_line_length)
    : in_(in),
      max_line_length_(max_line_length),
      buffer_(static_cast<size_t>(max_line_length) + 2) {}  // room for "\r" and NUL

absl::StatusOr<std::optional<absl::string_view>> LineReader::Next() {
  if (ended_) return std::nullopt;
  in_.getline(buffer_.data(), static_cast<std::streamsize>(buffer_.size()));
  const std::streamsize extracted = in_.gcount();
  if (in_.bad()) return absl::DataLossError("read error");
  const absl::Status too_long = absl::InvalidArgumentError(
      absl::StrCat("longer than ", max_line_length_, " characters"));
  if (in_.fail()) {
    if (in_.eof() && extracted == 0) return std::nullopt;  // end of input
    ++number_;
    return too_long;
  }
  ++number_;
  // gcount counts the extracted line break too, unless the input ended first.
  ended_ = in_.eof();
  absl::string_view line(buffer_.data(),
                         static_cast<size_t>(ended_ ? extracted : extracted - 1));
  if (absl::EndsWith(line, "\r")) line.remove_suffix(1);
  if (static_cast<int64_t>(line.size()) > max_line_length_) return too_long;
  return line;
}

absl::string_view TrimBlanks(absl::string_view field) {
  while (!field.empty() && (field.front() == ' ' || field.front() == '\t')) {
    field.remove_prefix(1);
  }
  while (!field.empty() && (field.back() == ' ' || field.back() == '\t')) {
    field.remove_suffix(1);
  }
  return field;
}

}  // namespace cmaps
