// The build summary a BuildEvent carries (summary_json), cut to fit one streamed
// message: the lists that grow with the input (the skipped files and the notes, one per
// affected file or shape) lose their tail, and a note says how much was left out. The
// full summary is what `cmaps build --summary` writes from the same collection.
#ifndef CMAPS_SERVER_BOUNDED_SUMMARY_H_
#define CMAPS_SERVER_BOUNDED_SUMMARY_H_

#include <cstddef>
#include <string>

#include "cmaps/pipeline/build_pipeline.h"

namespace cmaps::server {

// BuildSummaryJson(summary, collection), at most `max_bytes` long when the fixed part
// (counts, stage times, base shape names) fits.
std::string BoundedSummaryJson(BuildSummary summary, const BuiltCollection& collection,
                               size_t max_bytes);

}  // namespace cmaps::server

#endif  // CMAPS_SERVER_BOUNDED_SUMMARY_H_
