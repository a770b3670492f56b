// The one rule for shape names: what CSV files can hold unquoted and read back.
#include "cmaps/base/shape_name.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

namespace cmaps {
namespace {

using ::testing::HasSubstr;

TEST(ShapeNameTest, OrdinaryNamesAreAccepted) {
  for (const char* name :
       {"figure_00", "tr_reg_000", "a b", "cat-1.2", "x", "\xE7\x8C\xAB" /* U+732B */,
        "\xF0\x9F\x90\x88" /* U+1F408 */}) {
    EXPECT_TRUE(CheckShapeName(name).ok()) << name;
  }
  EXPECT_TRUE(CheckShapeName(std::string(kMaxShapeNameBytes, 'n')).ok());
}

TEST(ShapeNameTest, NamesCsvCannotHoldAreRefusedSayingWhy) {
  const struct {
    std::string name;
    const char* why;
  } cases[] = {
      {"", "is empty"},
      {"a,b", "comma"},
      {"a\nb", "control character"},
      {"a\rb", "control character"},
      {std::string("a\0b", 3), "control character"},
      {"a\tb", "control character"},
      {"a\x7f", "control character"},
      {"say\"hi\"", "double quote"},
      {" lead", "space"},
      {"trail ", "space"},
      {std::string(kMaxShapeNameBytes + 1, 'n'), "longer than 255"},
      {"\xFF", "UTF-8"},
      {"\xC3", "UTF-8"},              // truncated sequence
      {"\xC0\xAF", "UTF-8"},          // overlong '/'
      {"\xED\xA0\x80", "UTF-8"},      // a surrogate
      {"\xF4\x90\x80\x80", "UTF-8"},  // above U+10FFFF
  };
  for (const auto& c : cases) {
    const absl::Status status = CheckShapeName(c.name);
    EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument) << c.name;
    EXPECT_THAT(status.message(), HasSubstr(c.why)) << c.name;
    EXPECT_THAT(status.message(), HasSubstr("shape name '"));
    EXPECT_EQ(std::string(status.message()).find('\n'), std::string::npos)
        << "the message is one line";
  }
}

}  // namespace
}  // namespace cmaps
