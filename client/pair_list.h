// The --pairs file of `cmaps export`: one "source,target" pair of shape names per line,
// an optional header "source_shape,target_shape", blank lines skipped, fields trimmed
// of spaces and tabs, a UTF-8 byte order mark and "\r\n" line ends accepted (as the
// initial-maps reader does).
//
// A pair listed again is collapsed into its first listing, so the export is bounded by
// the distinct pairs (at most n^2), never by the file's length; PairList counts the
// repeats and names the first repeated line. Errors name the file and the 1-based line
// and quote at most a few dozen characters (base/message_quote.h).
#ifndef CMAPS_CLIENT_PAIR_LIST_H_
#define CMAPS_CLIENT_PAIR_LIST_H_

#include <cstdint>
#include <functional>
#include <istream>
#include <string>
#include <utility>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"

namespace cmaps::cli {

inline constexpr int kMaxPairLineLength = 4096;  // characters, line end excluded

struct PairList {
  std::vector<std::pair<int, int>> pairs;  // distinct, in the order first listed
  int64_t repeated = 0;                    // lines that listed a pair again
  int64_t first_repeated_line = 0;         // 0 when none
};

// `find_shape` gives a name's shape index, or -1. `name` prefixes error messages.
absl::StatusOr<PairList> ParsePairList(
    std::istream& in, const std::string& name,
    const std::function<int(absl::string_view)>& find_shape);

// As above from a file (OpenError when it cannot be opened).
absl::StatusOr<PairList> ReadPairList(
    const std::string& path, const std::function<int(absl::string_view)>& find_shape);

// "note: PATH: N repeated pair(s) exported once (first at line L)", what both exports
// print; empty when nothing was repeated.
std::string RepeatedPairsNote(const PairList& list, const std::string& path);

}  // namespace cmaps::cli

#endif  // CMAPS_CLIENT_PAIR_LIST_H_
