#include "pair_list.h"

#include "absl/container/flat_hash_set.h"
#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "cmaps/base/file_error.h"
#include "cmaps/base/input_file.h"
#include "cmaps/base/message_quote.h"

namespace cmaps::cli {
namespace {

absl::string_view Trim(absl::string_view field) {
  while (!field.empty() && (field.front() == ' ' || field.front() == '\t')) {
    field.remove_prefix(1);
  }
  while (!field.empty() && (field.back() == ' ' || field.back() == '\t')) {
    field.remove_suffix(1);
  }
  return field;
}

// Reads one line of at most kMaxPairLineLength characters into `line` (no line end).
// False at the end of input; an error for a longer line.
absl::StatusOr<bool> NextLine(std::istream& in, std::string& line) {
  line.clear();
  char c = 0;
  bool any = false;
  while (in.get(c)) {
    any = true;
    if (c == '\n') break;
    if (line.size() == kMaxPairLineLength + 1) {  // +1: room for a '\r' before '\n'
      return absl::InvalidArgumentError(
          absl::StrCat("longer than ", kMaxPairLineLength, " characters"));
    }
    line.push_back(c);
  }
  if (in.bad()) return absl::DataLossError("read error");
  if (absl::EndsWith(line, "\r")) line.pop_back();
  if (line.size() > kMaxPairLineLength) {
    return absl::InvalidArgumentError(
        absl::StrCat("longer than ", kMaxPairLineLength, " characters"));
  }
  return any;
}

absl::Status LineError(const std::string& name, int64_t number, absl::string_view what) {
  return absl::InvalidArgumentError(absl::StrCat(name, ":", number, ": ", what));
}

}  // namespace

absl::StatusOr<PairList> ParsePairList(
    std::istream& in, const std::string& name,
    const std::function<int(absl::string_view)>& find_shape) {
  PairList list;
  absl::flat_hash_set<std::pair<int, int>> seen;
  std::string line;
  for (int64_t number = 1;; ++number) {
    absl::StatusOr<bool> more = NextLine(in, line);
    if (!more.ok()) return LineError(name, number, more.status().message());
    if (!*more) break;
    absl::string_view text = line;
    if (number == 1 && absl::StartsWith(text, "\xEF\xBB\xBF")) text.remove_prefix(3);
    text = Trim(text);
    if (text.empty()) continue;
    const std::vector<absl::string_view> names = absl::StrSplit(text, ',');
    if (names.size() != 2) {
      return LineError(name, number,
                       absl::StrCat("expected source,target, got ", names.size(),
                                    " fields in ", QuoteInMessage(text)));
    }
    const absl::string_view source = Trim(names[0]), target = Trim(names[1]);
    if (source == "source_shape" && target == "target_shape") continue;  // a header
    const int i = find_shape(source);
    const int j = find_shape(target);
    if (i < 0 || j < 0) {
      return LineError(
          name, number,
          absl::StrCat("unknown shape ", QuoteInMessage(i < 0 ? source : target)));
    }
    if (!seen.emplace(i, j).second) {
      if (list.repeated++ == 0) list.first_repeated_line = number;
      continue;
    }
    list.pairs.emplace_back(i, j);
  }
  return list;
}

absl::StatusOr<PairList> ReadPairList(
    const std::string& path, const std::function<int(absl::string_view)>& find_shape) {
  absl::StatusOr<InputFile> file = InputFile::Open(path);
  if (!file.ok()) return file.status();
  return ParsePairList(*file->Stream(), path, find_shape);
}

std::string RepeatedPairsNote(const PairList& list, const std::string& path) {
  if (list.repeated == 0) return "";
  return absl::StrCat("note: ", path, ": ", list.repeated,
                      " repeated pair(s) exported once (first at line ",
                      list.first_repeated_line, ")");
}

}  // namespace cmaps::cli
