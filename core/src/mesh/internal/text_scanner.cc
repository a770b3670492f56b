#include "mesh/internal/text_scanner.h"

#include <charconv>
#include <cstring>
#include <system_error>

#include "absl/strings/escaping.h"
#include "absl/strings/str_cat.h"

namespace cmaps::mesh_internal {
namespace {

bool IsBlank(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v';
}

}  // namespace

TextScanner::TextScanner(absl::string_view text, char comment, bool backslash_continues)
    : text_(text), comment_(comment), backslash_continues_(backslash_continues) {}

void TextScanner::SkipBlanks() {
  while (pos_ < text_.size()) {
    const char c = text_[pos_];
    if (IsBlank(c)) {
      ++pos_;
    } else if (c == '\\' && backslash_continues_) {
      size_t next = pos_ + 1;
      if (next < text_.size() && text_[next] == '\r') ++next;
      if (next < text_.size() && text_[next] == '\n') {
        pos_ = next + 1;
        ++line_;
      } else {
        return;
      }
    } else {
      return;
    }
  }
}

bool TextScanner::AtEndOfLine() {
  SkipBlanks();
  return pos_ >= text_.size() || text_[pos_] == '\n' ||
         (comment_ != '\0' && text_[pos_] == comment_);
}

absl::string_view TextScanner::TokenOnLine() {
  if (AtEndOfLine()) return {};
  const size_t start = pos_;
  while (pos_ < text_.size()) {
    const char c = text_[pos_];
    if (IsBlank(c) || c == '\n' || (comment_ != '\0' && c == comment_)) break;
    if (c == '\\' && backslash_continues_) {
      size_t next = pos_ + 1;
      if (next < text_.size() && text_[next] == '\r') ++next;
      if (next < text_.size() && text_[next] == '\n') break;
    }
    ++pos_;
  }
  return text_.substr(start, pos_ - start);
}

void TextScanner::NextLine() {
  // A comment may hold a backslash: it does not continue the line.
  const size_t newline = text_.find('\n', pos_);
  if (newline == absl::string_view::npos) {
    pos_ = text_.size();
  } else {
    pos_ = newline + 1;
    ++line_;
  }
}

bool TextScanner::SkipBlankLines() {
  while (AtEndOfLine()) {
    if (pos_ >= text_.size()) return false;
    NextLine();
  }
  return true;
}

absl::string_view TextScanner::Token() {
  if (!SkipBlankLines()) return {};
  return TokenOnLine();
}

bool ParseDouble(absl::string_view token, double* value) {
  if (!token.empty() && token[0] == '+') token.remove_prefix(1);
  if (token.empty() || token[0] == '+') return false;
  const char* end = token.data() + token.size();
  const auto [ptr, error] =
      std::from_chars(token.data(), end, *value, std::chars_format::general);
  return error == std::errc() && ptr == end;
}

bool ParseInt64(absl::string_view token, int64_t* value) {
  if (!token.empty() && token[0] == '+') token.remove_prefix(1);
  if (token.empty() || token[0] == '+') return false;
  const char* end = token.data() + token.size();
  const auto [ptr, error] = std::from_chars(token.data(), end, *value);
  return error == std::errc() && ptr == end;
}

std::string Quote(absl::string_view token) {
  constexpr size_t kMaxChars = 32;
  const bool cut = token.size() > kMaxChars;
  if (cut) token = token.substr(0, kMaxChars);
  return absl::StrCat("'", absl::CHexEscape(token), cut ? "...'" : "'");
}

bool FindNul(absl::string_view text, size_t* offset) {
  const void* nul = std::memchr(text.data(), '\0', text.size());
  if (nul == nullptr) return false;
  *offset = static_cast<size_t>(static_cast<const char*>(nul) - text.data());
  return true;
}

absl::Status AtLine(const TextScanner& scanner, const absl::Status& status) {
  return absl::Status(status.code(),
                      absl::StrCat("line ", scanner.line(), ": ", status.message()));
}

absl::Status ErrorAtLine(const TextScanner& scanner, absl::string_view message) {
  return AtLine(scanner, absl::InvalidArgumentError(message));
}

}  // namespace cmaps::mesh_internal
