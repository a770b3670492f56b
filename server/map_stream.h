// GetMap and GetMaps: the rows of phi_ij for one or many pairs of one version, one
// pair after the other, in chunks of at most kMapChunkRows rows and at most
// ServerLimits::max_stream_message_bytes (1 MiB) serialized: the bytes are counted, since
// a row costs 1 to 15 bytes as packed varints (a negative int32 takes 10).
#ifndef CMAPS_SERVER_MAP_STREAM_H_
#define CMAPS_SERVER_MAP_STREAM_H_

#include <utility>
#include <vector>

#include "cmaps/v1/maps.pb.h"
#include "collection_registry.h"
#include "dense_map_cache.h"
#include "service_context.h"
#include "stream_writer.h"

namespace cmaps::server {

inline constexpr int kMapChunkRows = 65536;

// The rows of one map: source_vertices empty at the vertex level (row r is vertex r).
struct MapRows {
  std::vector<int> source_vertices;
  DenseMap target_vertices;
};

// phi_ij at `level`, from the cache (vertices) or the index (samples). Slow at the
// vertex level the first time: call from the pool.
absl::StatusOr<MapRows> ComputeMapRows(const LoadedVersion& version, int i, int j,
                                       v1::MapLevel level, DenseMapCache& cache);
// The initial map i -> j of the version's model graph as sample-level rows (none when
// the graph has no such map).
MapRows InitialMapRows(const LoadedVersion& version, int i, int j);

// Appends rows [first_row, end) of `rows` to *out, whose other fields are already set,
// and returns end: at most kMapChunkRows rows, and no more than keep
// out->ByteSizeLong() <= max_bytes (but always at least one row).
size_t FillMapChunk(const MapRows& rows, size_t first_row, size_t max_bytes,
                    v1::MapChunk* out);

class MapStream final : public StreamWriter<v1::MapChunk> {
 public:
  MapStream(grpc::CallbackServerContext* context, const ServiceContext& service,
            VersionPtr version, std::vector<std::pair<int, int>> pairs,
            v1::MapLevel level, bool initial = false);

 private:
  Produced Next(v1::MapChunk* out) override;
  grpc::Status Work() override;

  const ServiceContext& service_;
  const VersionPtr version_;
  const std::vector<std::pair<int, int>> pairs_;
  const v1::MapLevel level_;
  const bool initial_;  // the initial maps instead (sample level)
  size_t pair_ = 0;     // the pair being sent
  bool have_rows_ = false;
  MapRows rows_;
  size_t next_row_ = 0;
};

}  // namespace cmaps::server

#endif  // CMAPS_SERVER_MAP_STREAM_H_
