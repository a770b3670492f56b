// Snapshot encoding of a Network: what queries need (sample counts, base shapes, the map
// pairs of M_seed with their eq 14 weights), O(|M_seed| M) bytes and never the
// O(n^2 M) maps. The query index is rebuilt on decoding (QueryIndex::Build, one reverse
// Dijkstra per shape), so a decoded network answers exactly like the encoded one.
//
// Layout (little endian, ByteWriter): magic "CMNW", u32 version, u32 n, n x u32 M_i,
// u32 |B|, |B| x u32 base ids, u32 |M_seed|, then per pair: u32 base, u32 shape,
// f64 align_weight, u8 in_tree, M_b x i32 X, M_b x f32 X weights, M_j x i32 Y,
// M_j x f32 Y weights. Sizes are implied by the ids, so nothing is allocated from an
// unchecked count. The container (store/snapshot_file.h) adds the checksum.
#ifndef CMAPS_NETWORK_NETWORK_CODEC_H_
#define CMAPS_NETWORK_NETWORK_CODEC_H_

#include <span>
#include <string>
#include <string_view>

#include "absl/status/statusor.h"
#include "cmaps/network/network.h"
#include "cmaps/shape/shape.h"

namespace cmaps {

// The snapshot section (store/snapshot_file.h) that holds EncodeNetwork's bytes.
inline constexpr char kNetworkSectionTag[] = "NETW";

std::string EncodeNetwork(const Network& network);

// DataLoss for truncated or malformed bytes, InvalidArgument when the bytes do not fit
// `shapes` (count or sample counts). Never crashes on corrupt input.
absl::StatusOr<Network> DecodeNetwork(std::string_view bytes,
                                      std::span<const Shape> shapes);

}  // namespace cmaps

#endif  // CMAPS_NETWORK_NETWORK_CODEC_H_
