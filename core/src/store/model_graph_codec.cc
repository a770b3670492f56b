#include "cmaps/store/model_graph_codec.h"

#include "absl/strings/str_cat.h"
#include "cmaps/base/status_macros.h"
#include "cmaps/store/byte_io.h"

namespace cmaps {

std::string EncodeModelGraph(const ModelGraph& graph) {
  ByteWriter out;
  out.Put<uint64_t>(graph.maps().size());
  for (const InitialMap& map : graph.maps()) {
    out.Put<uint32_t>(map.source);
    out.Put<uint32_t>(map.target);
    out.Put<double>(map.weight);
    out.PutArray(map.map.data(), map.map.size());
  }
  return out.Release();
}

absl::StatusOr<ModelGraph> DecodeModelGraph(std::string_view bytes,
                                            std::span<const Shape> shapes) {
  const int n = static_cast<int>(shapes.size());
  const std::vector<int> samples_per_shape = SampleCounts(shapes);
  ByteReader in(bytes);
  CMAPS_ASSIGN_OR_RETURN(const uint64_t count, in.Get<uint64_t>());
  if (count > in.remaining()) return absl::DataLossError("initial maps: bad map count");
  ModelGraph graph(n);
  for (uint64_t m = 0; m < count; ++m) {
    InitialMap map;
    CMAPS_ASSIGN_OR_RETURN(const uint32_t source, in.Get<uint32_t>());
    CMAPS_ASSIGN_OR_RETURN(const uint32_t target, in.Get<uint32_t>());
    CMAPS_ASSIGN_OR_RETURN(map.weight, in.Get<double>());
    if (source >= static_cast<uint32_t>(n) || target >= static_cast<uint32_t>(n)) {
      return absl::DataLossError(absl::StrCat("initial map ", m, ": shape out of range"));
    }
    map.source = static_cast<int>(source);
    map.target = static_cast<int>(target);
    CMAPS_RETURN_IF_ERROR(in.GetArray(samples_per_shape[source], &map.map));
    const absl::Status added = graph.AddMap(std::move(map), samples_per_shape);
    if (!added.ok()) {
      return absl::DataLossError(absl::StrCat("initial map ", m, ": ", added.message()));
    }
  }
  if (in.remaining() != 0) return absl::DataLossError("initial maps: trailing bytes");
  return graph;
}

}  // namespace cmaps
