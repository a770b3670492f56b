// Network snapshot encoding; see the header for the layout.
#include "cmaps/network/network_codec.h"

#include <cmath>

#include "absl/strings/str_cat.h"
#include "cmaps/base/status_macros.h"
#include "cmaps/store/byte_io.h"

namespace cmaps {
namespace {

constexpr uint32_t kMagic = 0x574E4D43;  // "CMNW"
constexpr uint32_t kVersion = 1;

absl::Status Corrupt(absl::string_view what) {
  return absl::DataLossError(absl::StrCat("network snapshot: ", what));
}

}  // namespace

std::string EncodeNetwork(const Network& network) {
  ByteWriter w;
  w.Put<uint32_t>(kMagic);
  w.Put<uint32_t>(kVersion);
  w.Put<uint32_t>(network.num_shapes());
  for (int m : network.sample_counts()) w.Put<uint32_t>(m);
  w.Put<uint32_t>(network.base_shapes().size());
  for (int b : network.base_shapes()) w.Put<uint32_t>(b);
  w.Put<uint32_t>(network.seed().size());
  for (const SeedPair& p : network.seed()) {
    w.Put<uint32_t>(p.base);
    w.Put<uint32_t>(p.shape);
    w.Put<double>(p.align_weight);
    w.Put<uint8_t>(p.in_tree ? 1 : 0);
    w.PutArray(p.x.data(), p.x.size());
    w.PutArray(p.x_weights.data(), p.x_weights.size());
    w.PutArray(p.y.data(), p.y.size());
    w.PutArray(p.y_weights.data(), p.y_weights.size());
  }
  return w.Release();
}

absl::StatusOr<Network> DecodeNetwork(std::string_view bytes,
                                      std::span<const Shape> shapes) {
  ByteReader r(bytes);
  CMAPS_ASSIGN_OR_RETURN(const uint32_t magic, r.Get<uint32_t>());
  if (magic != kMagic) return Corrupt("not a network record");
  CMAPS_ASSIGN_OR_RETURN(const uint32_t version, r.Get<uint32_t>());
  if (version != kVersion) {
    return Corrupt(absl::StrCat("unsupported version ", version));
  }
  CMAPS_ASSIGN_OR_RETURN(const uint32_t n, r.Get<uint32_t>());
  if (n != shapes.size()) {
    return absl::InvalidArgumentError(
        absl::StrCat("snapshot has ", n, " shapes, ", shapes.size(), " given"));
  }
  std::vector<int> counts(n);
  for (uint32_t i = 0; i < n; ++i) {
    CMAPS_ASSIGN_OR_RETURN(const uint32_t m, r.Get<uint32_t>());
    if (static_cast<int64_t>(m) != shapes[i].num_samples()) {
      return absl::InvalidArgumentError(absl::StrCat("shape ", i, ": snapshot has ", m,
                                                     " samples, shape has ",
                                                     shapes[i].num_samples()));
    }
    counts[i] = static_cast<int>(m);
  }
  CMAPS_ASSIGN_OR_RETURN(const uint32_t num_bases, r.Get<uint32_t>());
  if (num_bases == 0 || num_bases > n) return Corrupt("bad base count");
  std::vector<int> bases(num_bases);
  for (uint32_t k = 0; k < num_bases; ++k) {
    CMAPS_ASSIGN_OR_RETURN(const uint32_t b, r.Get<uint32_t>());
    if (b >= n) return Corrupt("base id out of range");
    bases[k] = static_cast<int>(b);
  }
  CMAPS_ASSIGN_OR_RETURN(const uint32_t num_pairs, r.Get<uint32_t>());
  // A pair holds at least 17 bytes plus its maps: a first bound on the count. The
  // vector still grows only with the pairs actually read (a SeedPair takes several
  // times 17 bytes of memory, so sizing it from the count alone would not be bounded
  // by the record's size).
  if (num_pairs > r.remaining() / 17) return Corrupt("pair count exceeds the record");
  // Pairs are distinct (base, shape) with the base listed: at most |B| (n - 1).
  if (num_pairs > static_cast<uint64_t>(num_bases) * (n - 1)) {
    return Corrupt("more pairs than base shapes times shapes");
  }
  std::vector<SeedPair> seed;
  for (uint32_t k = 0; k < num_pairs; ++k) {
    SeedPair& p = seed.emplace_back();
    CMAPS_ASSIGN_OR_RETURN(const uint32_t base, r.Get<uint32_t>());
    CMAPS_ASSIGN_OR_RETURN(const uint32_t shape, r.Get<uint32_t>());
    if (base >= n || shape >= n || base == shape)
      return Corrupt("pair shape out of range");
    p.base = static_cast<int>(base);
    p.shape = static_cast<int>(shape);
    CMAPS_ASSIGN_OR_RETURN(p.align_weight, r.Get<double>());
    CMAPS_ASSIGN_OR_RETURN(const uint8_t in_tree, r.Get<uint8_t>());
    if (in_tree > 1) return Corrupt("bad tree flag");
    p.in_tree = in_tree == 1;
    const int mb = counts[base], mj = counts[shape];
    CMAPS_RETURN_IF_ERROR(r.GetArray(mb, &p.x));
    CMAPS_RETURN_IF_ERROR(r.GetArray(mb, &p.x_weights));
    CMAPS_RETURN_IF_ERROR(r.GetArray(mj, &p.y));
    CMAPS_RETURN_IF_ERROR(r.GetArray(mj, &p.y_weights));
  }
  if (r.remaining() != 0) return Corrupt("trailing bytes");
  absl::StatusOr<Network> network =
      Network::Create(std::move(counts), std::move(bases), std::move(seed));
  if (!network.ok()) return Corrupt(network.status().message());
  return network;
}

}  // namespace cmaps
