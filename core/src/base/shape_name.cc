#include "cmaps/base/shape_name.h"

#include <cstdint>
#include <string>

#include "absl/strings/str_cat.h"
#include "cmaps/base/message_quote.h"

namespace cmaps {
namespace {

// Length of the UTF-8 sequence that starts at text[i], or 0 when it is not valid
// (overlong forms, surrogates and code points above U+10FFFF are invalid).
size_t Utf8SequenceLength(absl::string_view text, size_t i) {
  const auto byte = [&](size_t k) { return static_cast<uint8_t>(text[k]); };
  const uint8_t lead = byte(i);
  if (lead < 0x80) return 1;
  size_t length = 0;
  uint32_t code = 0;
  if ((lead & 0xe0) == 0xc0) {
    length = 2;
    code = lead & 0x1f;
  } else if ((lead & 0xf0) == 0xe0) {
    length = 3;
    code = lead & 0x0f;
  } else if ((lead & 0xf8) == 0xf0) {
    length = 4;
    code = lead & 0x07;
  } else {
    return 0;
  }
  if (i + length > text.size()) return 0;
  for (size_t k = 1; k < length; ++k) {
    if ((byte(i + k) & 0xc0) != 0x80) return 0;
    code = (code << 6) | (byte(i + k) & 0x3f);
  }
  constexpr uint32_t kSmallest[] = {0, 0, 0x80, 0x800, 0x10000};
  if (code < kSmallest[length] || code > 0x10ffff) return 0;
  if (code >= 0xd800 && code <= 0xdfff) return 0;
  return length;
}

// What is wrong with `name`, or "" when nothing is.
std::string Problem(absl::string_view name) {
  if (name.empty()) return "is empty";
  if (name.size() > kMaxShapeNameBytes) {
    return absl::StrCat("is longer than ", kMaxShapeNameBytes, " bytes");
  }
  if (name.front() == ' ' || name.back() == ' ') {
    return "starts or ends with a space";
  }
  for (size_t i = 0; i < name.size();) {
    const char c = name[i];
    const auto byte = static_cast<uint8_t>(c);
    if (c == ',') return "contains a comma";
    if (c == '"') return "contains a double quote";
    if (byte < 0x20 || byte == 0x7f) return "contains a control character";
    const size_t length = Utf8SequenceLength(name, i);
    if (length == 0) return "is not valid UTF-8";
    i += length;
  }
  return "";
}

}  // namespace

absl::Status CheckShapeName(absl::string_view name) {
  const std::string problem = Problem(name);
  if (problem.empty()) return absl::OkStatus();
  return absl::InvalidArgumentError(absl::StrCat(
      "shape name ", QuoteInMessage(name), " ", problem,
      "; shape names are written unquoted in CSV files: use 1 to ", kMaxShapeNameBytes,
      " bytes of UTF-8 without commas, double quotes, control characters or "
      "surrounding spaces (rename the file)"));
}

}  // namespace cmaps
