// The --pairs file of `cmaps export` (client/pair_list.h): read from a regular file,
// and a FIFO given by mistake is refused at once rather than waited on.
#include "pair_list.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <string>
#include <utility>

#include "testing/fifo.h"
#include "testing/mesh_files.h"

namespace cmaps::cli {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::Pair;

int FindShape(absl::string_view name) {
  if (name == "a") return 0;
  if (name == "b") return 1;
  return -1;
}

TEST(PairListTest, ReadsAFileCollapsingRepeats) {
  const std::string path = (test::TestDir() / "pairs.csv").string();
  std::ofstream(path) << "source_shape,target_shape\na,b\n\nb , a\r\na,b\n";
  const absl::StatusOr<PairList> list = ReadPairList(path, FindShape);
  ASSERT_TRUE(list.ok()) << list.status();
  EXPECT_THAT(list->pairs, ElementsAre(Pair(0, 1), Pair(1, 0)));
  EXPECT_EQ(list->repeated, 1);
  EXPECT_EQ(list->first_repeated_line, 5);
}

TEST(PairListTest, AFifoIsRefusedWithoutBlocking) {
  const absl::Status status = test::ReadFromFifo(
      test::TestDir() / "pairs.fifo",
      [](const auto& path) { return ReadPairList(path.string(), FindShape).status(); });
  EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument) << status;
  EXPECT_THAT(std::string(status.message()), HasSubstr("not a regular file (a FIFO)"));
}

}  // namespace
}  // namespace cmaps::cli
