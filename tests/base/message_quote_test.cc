// Text quoted in messages stays short, on one line, and whole (no NUL cuts it).
#include "cmaps/base/message_quote.h"

#include <gtest/gtest.h>

#include <string>

namespace cmaps {
namespace {

TEST(MessageQuoteTest, ShortTextIsQuotedAsItIs) {
  EXPECT_EQ(QuoteInMessage("figure_00"), "'figure_00'");
  EXPECT_EQ(QuoteInMessage(""), "''");
  EXPECT_EQ(QuoteInMessage("caf\xC3\xA9"), "'caf\xC3\xA9'");  // UTF-8 kept
}

TEST(MessageQuoteTest, ControlBytesAreEscapedSoNothingIsCutOrSplit) {
  const std::string with_nul("a\0b", 3);
  EXPECT_EQ(QuoteInMessage(with_nul), "'a\\0b'");
  EXPECT_EQ(QuoteInMessage("x\ny\r\tz\x1b[31m\x7f"), "'x\\ny\\r\\tz\\x1b[31m\\x7f'");
}

TEST(MessageQuoteTest, HugeTextIsCutToAFewDozenCharacters) {
  const std::string line(10'000'000, 'a');
  const std::string quoted = QuoteInMessage(line);
  EXPECT_LT(quoted.size(), 80u);
  EXPECT_EQ(quoted, "'" + std::string(kMaxQuotedChars, 'a') + "...' (10000000 bytes)");
}

}  // namespace
}  // namespace cmaps
