// Quoting text from a user's file in an error message, so that a garbled input can make
// the message neither huge (a 10 MB line) nor cut short or multi-line (a NUL byte, a
// line break, a terminal escape): at most kMaxQuotedChars characters of the text, in
// single quotes, control bytes written as \t, \n, \r, \0 or \xNN.
#ifndef CMAPS_BASE_MESSAGE_QUOTE_H_
#define CMAPS_BASE_MESSAGE_QUOTE_H_

#include <cstddef>
#include <string>

#include "absl/strings/string_view.h"

namespace cmaps {

inline constexpr size_t kMaxQuotedChars = 40;

// 'text', or 'first 40 characters...' (then " (N bytes)" says how long it was).
std::string QuoteInMessage(absl::string_view text);

}  // namespace cmaps

#endif  // CMAPS_BASE_MESSAGE_QUOTE_H_
