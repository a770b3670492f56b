#include "cmaps/base/line_reader.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <vector>

namespace cmaps {
namespace {

// Every line of `text` until the end or the first error, and that error.
std::vector<std::string> ReadAll(const std::string& text, int max, absl::Status* error) {
  std::istringstream in(text);
  LineReader lines(in, max);
  std::vector<std::string> out;
  for (;;) {
    absl::StatusOr<std::optional<absl::string_view>> line = lines.Next();
    if (!line.ok()) {
      *error = line.status();
      return out;
    }
    if (!*line) return out;
    out.emplace_back(**line);
    EXPECT_EQ(lines.number(), static_cast<int64_t>(out.size()));
  }
}

TEST(LineReaderTest, LinesEndWithLfOrCrLfOrTheEndOfInput) {
  absl::Status error;
  EXPECT_THAT(ReadAll("a\r\nbb\n\nccc", 3, &error),
              ::testing::ElementsAre("a", "bb", "", "ccc"));
  EXPECT_TRUE(error.ok()) << error;
  EXPECT_THAT(ReadAll("", 3, &error), ::testing::IsEmpty());
  EXPECT_THAT(ReadAll("x\n", 3, &error), ::testing::ElementsAre("x"));
}

TEST(LineReaderTest, ALineOverTheBoundIsRefusedWithItsNumber) {
  for (const std::string& long_line :
       {std::string("abcd"), std::string("abcd\r"), std::string(100, 'x')}) {
    std::istringstream in("abc\nab\r\n" + long_line + "\nlater\n");
    LineReader lines(in, 3);
    ASSERT_TRUE(lines.Next().ok());
    ASSERT_TRUE(lines.Next().ok());
    const absl::StatusOr<std::optional<absl::string_view>> third = lines.Next();
    EXPECT_EQ(third.status().code(), absl::StatusCode::kInvalidArgument) << long_line;
    EXPECT_EQ(third.status().message(), "longer than 3 characters");
    EXPECT_EQ(lines.number(), 3);
  }
}

TEST(LineReaderTest, TrimBlanksRemovesSpacesAndTabsOnly) {
  EXPECT_EQ(TrimBlanks(" \t a b \t"), "a b");
  EXPECT_EQ(TrimBlanks("\r x \n"), "\r x \n");
  EXPECT_EQ(TrimBlanks("  "), "");
}

}  // namespace
}  // namespace cmaps
