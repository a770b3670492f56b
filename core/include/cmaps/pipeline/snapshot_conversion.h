// A built collection as a snapshot file (docs/SNAPSHOT.md), and back: which sections a
// snapshot holds and in what order they are decoded. Every section's tag is declared
// beside its codec (store/shape_codec.h, store/model_graph_codec.h,
// network/network_codec.h, pipeline/dense_data_codec.h).
#ifndef CMAPS_PIPELINE_SNAPSHOT_CONVERSION_H_
#define CMAPS_PIPELINE_SNAPSHOT_CONVERSION_H_

#include "absl/status/statusor.h"
#include "cmaps/store/snapshot_file.h"

namespace cmaps {

struct BuiltCollection;  // pipeline/build_pipeline.h

// The shapes always; M_init, the network and the dense-map data when the collection
// has them.
SnapshotFile ToSnapshot(const BuiltCollection& collection);

// DataLoss when the shape section is missing or a section is corrupt; the query index
// is rebuilt from the network section.
absl::StatusOr<BuiltCollection> FromSnapshot(const SnapshotFile& file);

}  // namespace cmaps

#endif  // CMAPS_PIPELINE_SNAPSHOT_CONVERSION_H_
