// Fuzz target of the server's request validation (issue 12: "the request validation of
// every RPC" that can run without a network). The first byte picks the request message,
// the rest is parsed as it (ParseFromArray, as gRPC would), and the request goes to the
// functions the services call before and while they answer, against FuzzVersion():
//   0 LookupPointsRequest  LookupPoints (ids, the point limit, with_route)
//   1 GetMapRequest        CheckMapLevel, MapRequestPair, then the rows (ComputeMapRows)
//                          cut into chunks (FillMapChunk)
//   2 GetMapsRequest       CheckMapLevel, MapsRequestPairs, then each pair's rows
//                          (InitialMapRows with `initial`) and chunks
//   3 BuildHeader          ReadBuildHeader (collection name, ToBuildOptions, files)
//   4 BuildOptions         ToBuildOptions
// Not reached here: the CollectionRef resolution (the registry reads the data folder)
// and the token check (it needs a gRPC context); server_test covers both.
#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include "build_upload.h"
#include "dense_map_cache.h"
#include "fuzz_version.h"
#include "map_request.h"
#include "map_stream.h"
#include "point_lookup.h"

namespace cmaps::fuzz {
namespace {

// The stream's bounds, with a small byte bound so that answers outgrow it too.
constexpr server::LookupBounds kLookupBounds{4096, 4096};
constexpr size_t kChunkBytes = 256;  // small chunks, so that maps span several

const server::LoadedVersion& Version() {
  static const server::LoadedVersion* version = [] {
    absl::StatusOr<const server::LoadedVersion*> built = FuzzVersion();
    if (!built.ok()) std::abort();  // no version: every input would be meaningless
    return *built;
  }();
  return *version;
}

void StreamRows(const server::MapRows& rows) {
  const size_t total = rows.target_vertices ? rows.target_vertices->size() : 0;
  for (size_t first = 0; first < total;) {
    v1::MapChunk chunk;
    const size_t end = server::FillMapChunk(rows, first, kChunkBytes, &chunk);
    if (end <= first) std::abort();  // a chunk must make progress
    first = end;
  }
}

void Rows(int i, int j, v1::MapLevel level, bool initial) {
  static server::DenseMapCache cache(int64_t{16} << 20);
  if (initial) {
    StreamRows(server::InitialMapRows(Version(), i, j));
    return;
  }
  absl::StatusOr<server::MapRows> rows =
      server::ComputeMapRows(Version(), i, j, level, cache);
  if (rows.ok()) StreamRows(*rows);
}

template <typename Message>
bool Parse(const uint8_t* data, size_t size, Message* message) {
  return message->ParseFromArray(data, static_cast<int>(size));
}

}  // namespace
}  // namespace cmaps::fuzz

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace cmaps;  // NOLINT: one function over many namespaces
  if (size == 0) return 0;
  const uint8_t rpc = data[0];
  ++data;
  --size;
  switch (rpc % 5) {
    case 0: {
      v1::LookupPointsRequest request;
      if (!fuzz::Parse(data, size, &request)) return 0;
      v1::LookupPointsResponse response;
      (void)server::LookupPoints(fuzz::Version(), request, fuzz::kLookupBounds,
                                 &response);
      break;
    }
    case 1: {
      v1::GetMapRequest request;
      if (!fuzz::Parse(data, size, &request)) return 0;
      if (!server::CheckMapLevel(request.level()).ok()) return 0;
      absl::StatusOr<std::pair<int, int>> ij =
          server::MapRequestPair(fuzz::Version(), request);
      if (ij.ok()) fuzz::Rows(ij->first, ij->second, request.level(), false);
      break;
    }
    case 2: {
      v1::GetMapsRequest request;
      if (!fuzz::Parse(data, size, &request)) return 0;
      if (!server::CheckMapLevel(request.level()).ok()) return 0;
      absl::StatusOr<std::vector<std::pair<int, int>>> pairs =
          server::MapsRequestPairs(fuzz::Version(), request);
      if (!pairs.ok()) return 0;
      for (const auto& [i, j] : *pairs) {
        fuzz::Rows(i, j, request.level(), request.initial());
      }
      break;
    }
    case 3: {
      v1::BuildHeader header;
      if (!fuzz::Parse(data, size, &header)) return 0;
      server::BuildRequest request;
      (void)server::ReadBuildHeader(header, server::ServerLimits{}, &request);
      break;
    }
    default: {
      v1::BuildOptions options;
      if (!fuzz::Parse(data, size, &options)) return 0;
      (void)server::ToBuildOptions(options, server::ServerLimits{});
      break;
    }
  }
  return 0;
}
