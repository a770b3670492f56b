// A cursor over the text of an ascii mesh file: whitespace-separated tokens, line by
// line, with line numbers for error messages. Never allocates; tokens are views into
// the text.
#ifndef CMAPS_MESH_INTERNAL_TEXT_SCANNER_H_
#define CMAPS_MESH_INTERNAL_TEXT_SCANNER_H_

#include <cstddef>
#include <cstdint>
#include <string>

#include "absl/status/status.h"
#include "absl/strings/string_view.h"

namespace cmaps::mesh_internal {

class TextScanner {
 public:
  // `comment`: a character that starts a comment running to the end of the line ('\0'
  // for none). `backslash_continues`: a backslash right before a line end joins the
  // next line to this one (OBJ).
  explicit TextScanner(absl::string_view text, char comment = '\0',
                       bool backslash_continues = false);

  // The next token on the current line; empty at the end of the line (or a comment).
  absl::string_view TokenOnLine();
  // True when only blanks or a comment remain on the current line.
  bool AtEndOfLine();
  // Moves past the end of the current line.
  void NextLine();
  // Moves to the start of the next line holding a token; false at the end of the text.
  bool SkipBlankLines();
  // The next token, crossing line ends; empty at the end of the text.
  absl::string_view Token();

  int line() const { return line_; }      // 1-based line of the cursor
  size_t offset() const { return pos_; }  // byte offset of the cursor
  size_t remaining() const { return text_.size() - pos_; }

 private:
  void SkipBlanks();  // spaces, tabs, CR, FF, VT and continuations; not line ends

  absl::string_view text_;
  size_t pos_ = 0;
  int line_ = 1;
  char comment_;
  bool backslash_continues_;
};

// Whole-token number parsing (locale independent). ParseDouble accepts what strtod
// does apart from hex, plus a leading '+'; "nan" and "inf" parse (callers reject them
// with a precise message). False on anything else, including out-of-range values.
bool ParseDouble(absl::string_view token, double* value);
bool ParseInt64(absl::string_view token, int64_t* value);

// A token made safe to quote in an error message: escaped, at most 32 characters.
std::string Quote(absl::string_view token);

// True if `text` holds a NUL byte (a text format never does; binary garbage nearly
// always does). Sets `*offset` to the first one.
bool FindNul(absl::string_view text, size_t* offset);

// `status` with "line N: " (the scanner's current line) before its message.
absl::Status AtLine(const TextScanner& scanner, const absl::Status& status);
// An InvalidArgument error at the scanner's current line.
absl::Status ErrorAtLine(const TextScanner& scanner, absl::string_view message);

}  // namespace cmaps::mesh_internal

#endif  // CMAPS_MESH_INTERNAL_TEXT_SCANNER_H_
