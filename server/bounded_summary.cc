#include "bounded_summary.h"

#include "absl/strings/str_cat.h"
#include "cmaps/pipeline/summary_json.h"

namespace cmaps::server {

std::string BoundedSummaryJson(BuildSummary summary, const BuiltCollection& collection,
                               size_t max_bytes) {
  std::string json = BuildSummaryJson(summary, collection);
  const size_t skipped = summary.skipped.size();
  const size_t notes = summary.input_notes.size();
  // Halve both lists until the document fits: a few passes even for 10^5 entries.
  size_t keep_skipped = skipped;
  size_t keep_notes = notes;
  while (json.size() > max_bytes && (keep_skipped > 0 || keep_notes > 0)) {
    keep_skipped /= 2;
    keep_notes /= 2;
    summary.skipped.resize(keep_skipped);
    summary.input_notes.resize(keep_notes);
    summary.input_notes.push_back(absl::StrCat(
        "left out: ", skipped - keep_skipped, " of ", skipped, " skipped files and ",
        notes - keep_notes, " of ", notes, " notes, to keep the summary within ",
        max_bytes, " bytes (the whole summary: cmaps build --summary)"));
    json = BuildSummaryJson(summary, collection);
    summary.input_notes.pop_back();
  }
  return json;
}

}  // namespace cmaps::server
