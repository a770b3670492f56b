// The one AttributeKind conversion the server and the remote CLI share.
#include "convert/attribute_kind.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace cmaps::convert {
namespace {

TEST(AttributeKindTest, EveryCoreKindRoundTripsToADistinctProtoKind) {
  const AttributeKind kinds[] = {AttributeKind::kScalar, AttributeKind::kVector,
                                 AttributeKind::kColor, AttributeKind::kUv,
                                 AttributeKind::kLabel};
  const v1::AttributeKind expected[] = {
      v1::ATTRIBUTE_KIND_SCALAR, v1::ATTRIBUTE_KIND_VECTOR, v1::ATTRIBUTE_KIND_COLOR,
      v1::ATTRIBUTE_KIND_UV, v1::ATTRIBUTE_KIND_LABEL};
  for (int k = 0; k < 5; ++k) {
    EXPECT_EQ(ToProtoKind(kinds[k]), expected[k]);
    const absl::StatusOr<AttributeKind> back = FromProtoKind(expected[k]);
    ASSERT_TRUE(back.ok()) << back.status();
    EXPECT_EQ(*back, kinds[k]);
  }
}

TEST(AttributeKindTest, UnspecifiedAndUnknownKindsAreRefusedNamingTheField) {
  for (const int value : {0, 99}) {
    const absl::StatusOr<AttributeKind> kind =
        FromProtoKind(static_cast<v1::AttributeKind>(value));
    EXPECT_EQ(kind.status().code(), absl::StatusCode::kInvalidArgument);
    EXPECT_THAT(std::string(kind.status().message()),
                ::testing::StartsWith("kind: must be"));
  }
}

}  // namespace
}  // namespace cmaps::convert
