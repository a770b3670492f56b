#include "mesh/internal/ply_header.h"

#include <algorithm>
#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "mesh/internal/text_scanner.h"

namespace cmaps::mesh_internal {
namespace {

bool ParseType(absl::string_view name, PlyType* type) {
  static constexpr struct {
    absl::string_view name;
    PlyType type;
  } kTypes[] = {{"char", PlyType::kInt8},      {"int8", PlyType::kInt8},
                {"uchar", PlyType::kUint8},    {"uint8", PlyType::kUint8},
                {"short", PlyType::kInt16},    {"int16", PlyType::kInt16},
                {"ushort", PlyType::kUint16},  {"uint16", PlyType::kUint16},
                {"int", PlyType::kInt32},      {"int32", PlyType::kInt32},
                {"uint", PlyType::kUint32},    {"uint32", PlyType::kUint32},
                {"float", PlyType::kFloat32},  {"float32", PlyType::kFloat32},
                {"double", PlyType::kFloat64}, {"float64", PlyType::kFloat64}};
  for (const auto& t : kTypes) {
    if (t.name == name) {
      *type = t.type;
      return true;
    }
  }
  return false;
}

absl::Status HeaderError(int line, absl::string_view message) {
  return absl::InvalidArgumentError(absl::StrCat("header line ", line, ": ", message));
}

absl::Status ParseFormat(const std::vector<absl::string_view>& words, int line,
                         PlyHeader* header) {
  if (words.size() != 3) return HeaderError(line, "expected \"format <encoding> 1.0\"");
  if (words[1] == "ascii") {
    header->encoding = PlyEncoding::kAscii;
  } else if (words[1] == "binary_little_endian") {
    header->encoding = PlyEncoding::kLittleEndian;
  } else if (words[1] == "binary_big_endian") {
    header->encoding = PlyEncoding::kBigEndian;
  } else {
    return HeaderError(line, absl::StrCat("unknown format ", Quote(words[1])));
  }
  return absl::OkStatus();
}

absl::Status ParseElement(const std::vector<absl::string_view>& words, int line,
                          PlyHeader* header) {
  PlyElement element;
  if (words.size() != 3 || !ParseInt64(words[2], &element.count) || element.count < 0) {
    return HeaderError(line, "expected \"element <name> <count>\" with count >= 0");
  }
  element.name = std::string(words[1]);
  header->elements.push_back(std::move(element));
  return absl::OkStatus();
}

absl::Status ParseProperty(const std::vector<absl::string_view>& words, int line,
                           PlyHeader* header) {
  if (header->elements.empty()) return HeaderError(line, "property before any element");
  PlyHeaderProperty property;
  bool ok = false;
  if (words.size() == 3) {
    ok = ParseType(words[1], &property.type);
    property.name = std::string(words[2]);
  } else if (words.size() == 5 && words[1] == "list") {
    property.is_list = true;
    ok = ParseType(words[2], &property.count_type) && IsInteger(property.count_type) &&
         ParseType(words[3], &property.type);
    property.name = std::string(words[4]);
  }
  if (!ok) {
    return HeaderError(line,
                       "expected \"property <type> <name>\" or \"property list "
                       "<integer type> <type> <name>\"");
  }
  header->elements.back().properties.push_back(std::move(property));
  return absl::OkStatus();
}

}  // namespace

absl::Status ParsePlyHeader(absl::string_view data, PlyHeader* header) {
  size_t pos = 0;
  int line = 0;
  bool have_format = false;
  while (true) {
    if (pos >= data.size()) {
      return absl::InvalidArgumentError(
          line == 0 ? "empty file" : "no end_header line (truncated header?)");
    }
    size_t end = data.find('\n', pos);
    if (end == absl::string_view::npos) end = data.size();
    absl::string_view text = data.substr(pos, end - pos);
    if (!text.empty() && text.back() == '\r') text.remove_suffix(1);
    pos = std::min(end + 1, data.size());
    ++line;
    if (line == 1) {
      if (text != "ply")
        return absl::InvalidArgumentError("not a PLY file (no 'ply' line)");
      continue;
    }
    const std::vector<absl::string_view> words =
        absl::StrSplit(text, absl::ByAnyChar(" \t"), absl::SkipEmpty());
    if (words.empty()) continue;
    const absl::string_view keyword = words[0];
    if (keyword == "comment" || keyword == "obj_info") continue;
    if (keyword == "end_header") {
      if (!have_format) return HeaderError(line, "no format line before end_header");
      header->body_offset = pos;
      header->body_line = line + 1;
      return absl::OkStatus();
    }
    absl::Status status;
    if (keyword == "format") {
      status = ParseFormat(words, line, header);
      have_format = true;
    } else if (keyword == "element") {
      status = ParseElement(words, line, header);
    } else if (keyword == "property") {
      status = ParseProperty(words, line, header);
    } else {
      status = HeaderError(line, absl::StrCat("unknown keyword ", Quote(keyword)));
    }
    if (!status.ok()) return status;
  }
}

const char* PlyFormatName(PlyEncoding encoding) {
  return encoding == PlyEncoding::kAscii          ? "ply ascii"
         : encoding == PlyEncoding::kLittleEndian ? "ply binary_little_endian"
                                                  : "ply binary_big_endian";
}

absl::Status FindPlyElement(const PlyHeader& header, absl::string_view name, int* index) {
  *index = -1;
  for (int e = 0; e < static_cast<int>(header.elements.size()); ++e) {
    if (header.elements[e].name != name) continue;
    if (*index != -1) {
      return absl::InvalidArgumentError(absl::StrCat("two \"", name, "\" elements"));
    }
    *index = e;
  }
  return absl::OkStatus();
}

}  // namespace cmaps::mesh_internal
