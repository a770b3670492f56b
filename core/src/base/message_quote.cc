#include "cmaps/base/message_quote.h"

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"

namespace cmaps {
namespace {

void AppendEscaped(char c, std::string* out) {
  switch (c) {
    case '\t':
      out->append("\\t");
      return;
    case '\n':
      out->append("\\n");
      return;
    case '\r':
      out->append("\\r");
      return;
    case '\0':
      out->append("\\0");
      return;
    default:
      break;
  }
  const auto byte = static_cast<unsigned char>(c);
  if (byte < 0x20 || byte == 0x7f) {
    absl::StrAppendFormat(out, "\\x%02x", byte);
  } else {
    out->push_back(c);
  }
}

}  // namespace

std::string QuoteInMessage(absl::string_view text) {
  std::string quoted = "'";
  const absl::string_view shown = text.substr(0, kMaxQuotedChars);
  for (const char c : shown) AppendEscaped(c, &quoted);
  if (shown.size() == text.size()) return absl::StrCat(quoted, "'");
  return absl::StrCat(quoted, "...' (", text.size(), " bytes)");
}

}  // namespace cmaps
