// Encoding of the model graph M_init (the initial maps on samples) as a snapshot
// section, so `cmaps export --initial` can give the user back what the build started
// from.
#ifndef CMAPS_STORE_MODEL_GRAPH_CODEC_H_
#define CMAPS_STORE_MODEL_GRAPH_CODEC_H_

#include <span>
#include <string>
#include <string_view>

#include "absl/status/statusor.h"
#include "cmaps/maps/model_graph.h"
#include "cmaps/shape/shape.h"

namespace cmaps {

inline constexpr char kModelGraphSectionTag[] = "INIT";

// u64 map count, then per map: u32 source, u32 target, f64 weight, M_source x i32 images
// (kUnmapped allowed). Sizes are implied by the shapes' sample counts.
std::string EncodeModelGraph(const ModelGraph& graph);

// DataLoss on truncated or malformed bytes; every map re-validated by ModelGraph::AddMap.
absl::StatusOr<ModelGraph> DecodeModelGraph(std::string_view bytes,
                                            std::span<const Shape> shapes);

}  // namespace cmaps

#endif  // CMAPS_STORE_MODEL_GRAPH_CODEC_H_
