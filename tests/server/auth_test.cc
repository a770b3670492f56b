// Token files of cmaps-server (server/auth.h): one non-empty line each, and a FIFO
// given as a token file is refused at once rather than waited on at start.
#include "auth.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "testing/fifo.h"
#include "testing/mesh_files.h"

namespace cmaps::server {
namespace {

using ::testing::HasSubstr;

TEST(TokenAuthTest, ReadsOneLineTokenFiles) {
  const auto dir = test::TestDir();
  std::ofstream(dir / "write.token") << "  w-token \n";
  std::ofstream(dir / "two.token") << "one\ntwo\n";
  const absl::StatusOr<TokenAuth> auth = TokenAuth::FromFiles(dir / "write.token", "");
  ASSERT_TRUE(auth.ok()) << auth.status();
  EXPECT_FALSE(auth->open());
  EXPECT_EQ(TokenAuth::FromFiles(dir / "two.token", "").status().code(),
            absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(TokenAuth::FromFiles("", dir / "missing.token").status().code(),
            absl::StatusCode::kNotFound);
}

TEST(TokenAuthTest, AFifoIsRefusedWithoutBlocking) {
  const absl::Status status = test::ReadFromFifo(
      test::TestDir() / "token.fifo",
      [](const auto& path) { return TokenAuth::FromFiles(path, "").status(); });
  EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument) << status;
  EXPECT_THAT(std::string(status.message()), HasSubstr("not a regular file (a FIFO)"));
}

}  // namespace
}  // namespace cmaps::server
