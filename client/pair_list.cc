#include "pair_list.h"

#include "absl/container/flat_hash_set.h"
#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "cmaps/base/file_error.h"
#include "cmaps/base/input_file.h"
#include "cmaps/base/line_reader.h"
#include "cmaps/base/message_quote.h"

namespace cmaps::cli {
namespace {

absl::Status LineError(const std::string& name, int64_t number, absl::string_view what) {
  return absl::InvalidArgumentError(absl::StrCat(name, ":", number, ": ", what));
}

}  // namespace

absl::StatusOr<PairList> ParsePairList(
    std::istream& in, const std::string& name,
    const std::function<int(absl::string_view)>& find_shape) {
  PairList list;
  absl::flat_hash_set<std::pair<int, int>> seen;
  LineReader lines(in, kMaxPairLineLength);
  for (;;) {
    absl::StatusOr<std::optional<absl::string_view>> line = lines.Next();
    const int64_t number = lines.number();
    if (!line.ok()) return LineError(name, number, line.status().message());
    if (!*line) break;
    absl::string_view text = **line;
    if (number == 1 && absl::StartsWith(text, "\xEF\xBB\xBF")) text.remove_prefix(3);
    text = TrimBlanks(text);
    if (text.empty()) continue;
    const std::vector<absl::string_view> names = absl::StrSplit(text, ',');
    if (names.size() != 2) {
      return LineError(name, number,
                       absl::StrCat("expected source,target, got ", names.size(),
                                    " fields in ", QuoteInMessage(text)));
    }
    const absl::string_view source = TrimBlanks(names[0]), target = TrimBlanks(names[1]);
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
