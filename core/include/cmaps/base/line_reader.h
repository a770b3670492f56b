// The lines of a text input one at a time, each bounded in length, for the readers of
// line-based user files (the initial-map CSV, the pairs list): nothing is sized from the
// input beyond the bound.
#ifndef CMAPS_BASE_LINE_READER_H_
#define CMAPS_BASE_LINE_READER_H_

#include <cstdint>
#include <istream>
#include <optional>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"

namespace cmaps {

// Lines of at most max_line_length characters, "\r\n" or "\n" ended (or by the end of
// input), with their 1-based numbers. The errors name no place: the caller adds the
// file and number() (the line at fault).
class LineReader {
 public:
  LineReader(std::istream& in, int max_line_length);

  // The next line (valid until the next call), or nullopt at the end of input.
  // InvalidArgument "longer than N characters", or DataLoss "read error".
  absl::StatusOr<std::optional<absl::string_view>> Next();
  // The number of the line Next() returned or refused last.
  int64_t number() const { return number_; }

 private:
  std::istream& in_;
  int max_line_length_;
  std::vector<char> buffer_;
  int64_t number_ = 0;
  bool ended_ = false;
};

// `field` without its leading and trailing spaces and tabs.
absl::string_view TrimBlanks(absl::string_view field);

}  // namespace cmaps

#endif  // CMAPS_BASE_LINE_READER_H_
