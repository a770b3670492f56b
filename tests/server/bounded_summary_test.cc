#include "bounded_summary.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

#include "absl/strings/str_cat.h"
#include "cmaps/pipeline/summary_json.h"

namespace cmaps::server {
namespace {

using ::testing::HasSubstr;

BuildSummary SummaryWithNotes(int notes, int skipped) {
  BuildSummary summary;
  summary.num_shapes = notes;
  for (int k = 0; k < notes; ++k) {
    summary.input_notes.push_back(
        absl::StrCat("figure_", k, ".off: 12 duplicate vertices merged"));
  }
  for (int k = 0; k < skipped; ++k)
    summary.skipped.push_back({absl::StrCat("broken_", k, ".obj"), "no faces"});
  return summary;
}

TEST(BoundedSummaryTest, ASummaryThatFitsIsTheWholeSummary) {
  const BuildSummary summary = SummaryWithNotes(20, 3);
  const BuiltCollection collection;
  EXPECT_EQ(BoundedSummaryJson(summary, collection, 1 << 20),
            BuildSummaryJson(summary, collection));
}

TEST(BoundedSummaryTest, LongListsLoseTheirTailAndSaySo) {
  // 40k notes and 10k skipped files: about 2.5 MB as a whole.
  const BuildSummary summary = SummaryWithNotes(40'000, 10'000);
  const BuiltCollection collection;
  const size_t whole = BuildSummaryJson(summary, collection).size();
  const size_t bound = size_t{3} << 18;  // the server's: 3/4 of 1 MiB
  ASSERT_GT(whole, 2 * bound);
  const std::string json = BoundedSummaryJson(summary, collection, bound);
  EXPECT_LE(json.size(), bound);
  EXPECT_GT(json.size(), bound / 2);  // halving: at least half the room is used
  // The kept entries are the first ones, in order, and the cut is announced.
  EXPECT_THAT(json, HasSubstr("figure_0.off: 12 duplicate"));
  EXPECT_THAT(json, HasSubstr("broken_0.obj"));
  EXPECT_THAT(json, ::testing::Not(HasSubstr("figure_39999.off")));
  EXPECT_THAT(json, HasSubstr("of 40000 notes, to keep the summary within 786432 bytes"));
  EXPECT_THAT(json, HasSubstr("of 10000 skipped files"));
}

}  // namespace
}  // namespace cmaps::server
