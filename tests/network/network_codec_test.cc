// Network snapshot encoding: round trip, and corrupt bytes (every truncation, byte
// flips at every position) give an error or a valid network, never a crash.
#include "cmaps/network/network_codec.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <iostream>

#include "cmaps/store/byte_io.h"
#include "testing/largest_allocation.h"
#include "testing/network_collections.h"

namespace cmaps {
namespace {

using test::MakeBaseMaps;
using test::MakeCollection;

TEST(NetworkCodecTest, RoundTripAnswersTheSame) {
  const auto c = MakeCollection(5, 16, 0.02, 3, /*vary_sizes=*/true);
  const auto bases = MakeBaseMaps(c, {1, 3}, 0.2, 0.05, 4);
  absl::StatusOr<Network> network =
      BuildNetwork(c.shapes, bases, CollectionSigma(c.shapes), NetworkOptions());
  ASSERT_TRUE(network.ok()) << network.status();
  const std::string bytes = EncodeNetwork(*network);
  absl::StatusOr<Network> decoded = DecodeNetwork(bytes, c.shapes);
  ASSERT_TRUE(decoded.ok()) << decoded.status();
  EXPECT_EQ(decoded->base_shapes(), network->base_shapes());
  ASSERT_EQ(decoded->seed().size(), network->seed().size());
  for (size_t k = 0; k < network->seed().size(); ++k) {
    EXPECT_EQ(decoded->seed()[k].x, network->seed()[k].x);
    EXPECT_EQ(decoded->seed()[k].y_weights, network->seed()[k].y_weights);
    EXPECT_EQ(decoded->seed()[k].in_tree, network->seed()[k].in_tree);
  }
  for (int i = 0; i < 5; ++i) {
    for (int s = 0; s < network->num_samples(i); ++s) {
      for (int j = 0; j < 5; ++j) {
        const PointLookup a = *network->Lookup(i, s, j);
        const PointLookup b = *decoded->Lookup(i, s, j);
        EXPECT_EQ(a.image, b.image);
        EXPECT_EQ(a.route, b.route);
        if (std::isfinite(a.distance)) {
          EXPECT_EQ(a.distance, b.distance);
        }
      }
    }
  }
  EXPECT_EQ(EncodeNetwork(*decoded), bytes);
  // The encoding holds M_seed, not the n^2 M maps.
  size_t seed_bytes = 0;
  for (const SeedPair& p : network->seed()) seed_bytes += 8 * (p.x.size() + p.y.size());
  EXPECT_LT(bytes.size(), seed_bytes + 1000);
}

TEST(NetworkCodecTest, RejectsShapesThatDoNotFit) {
  const auto c = MakeCollection(3, 8, 0.02, 5);
  absl::StatusOr<Network> network = BuildNetwork(
      c.shapes, MakeBaseMaps(c, {0}, 0.1, 0.0, 1), CollectionSigma(c.shapes), {});
  ASSERT_TRUE(network.ok());
  const std::string bytes = EncodeNetwork(*network);
  std::vector<Shape> fewer(c.shapes.begin(), c.shapes.end() - 1);
  EXPECT_FALSE(DecodeNetwork(bytes, fewer).ok());
  std::vector<Shape> other = c.shapes;
  other[1] = MakeCollection(1, 7, 0.02, 6).shapes[0];
  EXPECT_FALSE(DecodeNetwork(bytes, other).ok());
}

TEST(NetworkCodecTest, APairCountIsNotTrustedForAllocation) {
  // A record claiming as many pairs as 17-byte slots remain, whose first pair is
  // invalid: the decoder must fail without allocating room for all the claimed pairs
  // (a SeedPair is several times 17 bytes).
  std::vector<Shape> shapes = {MakeCollection(1, 1, 0.0, 1).shapes[0],
                               MakeCollection(1, 1, 0.0, 2).shapes[0]};
  const size_t padding = 17 * 100'000;
  ByteWriter w;
  w.Put<uint32_t>(0x574E4D43);  // "CMNW"
  w.Put<uint32_t>(1);
  w.Put<uint32_t>(2);                              // shapes
  for (int k = 0; k < 2; ++k) w.Put<uint32_t>(1);  // samples
  w.Put<uint32_t>(1);                              // bases
  w.Put<uint32_t>(0);
  w.Put<uint32_t>(padding / 17);                                 // pairs
  std::string bytes = w.Release() + std::string(padding, '\0');  // pair (0, 0): invalid
  absl::StatusOr<Network> decoded;
  const size_t largest =
      test::LargestAllocationDuring([&] { decoded = DecodeNetwork(bytes, shapes); });
  EXPECT_EQ(decoded.status().code(), absl::StatusCode::kDataLoss) << decoded.status();
  EXPECT_LE(largest, bytes.size());
}

TEST(NetworkCodecTest, CorruptBytesNeverCrash) {
  const auto c = MakeCollection(3, 6, 0.02, 8);
  absl::StatusOr<Network> network = BuildNetwork(
      c.shapes, MakeBaseMaps(c, {0, 2}, 0.2, 0.1, 2), CollectionSigma(c.shapes), {});
  ASSERT_TRUE(network.ok());
  const std::string bytes = EncodeNetwork(*network);
  for (size_t size = 0; size < bytes.size(); ++size) {
    EXPECT_FALSE(DecodeNetwork(bytes.substr(0, size), c.shapes).ok()) << size;
  }
  EXPECT_FALSE(DecodeNetwork(bytes + "x", c.shapes).ok());
  int accepted = 0;
  for (size_t at = 0; at < bytes.size(); ++at) {
    for (unsigned char flip : {0x01, 0x80, 0xff}) {
      std::string bad = bytes;
      bad[at] = static_cast<char>(bad[at] ^ flip);
      absl::StatusOr<Network> decoded = DecodeNetwork(bad, c.shapes);
      if (!decoded.ok()) continue;
      ++accepted;  // a flip that still decodes (e.g. a weight) gives a usable network
      for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) {
          EXPECT_TRUE(decoded->MapSamples(i, j).ok());
          EXPECT_TRUE(decoded->Lookup(i, 0, j).ok());
        }
      }
    }
  }
  std::cout << accepted << " of " << 3 * bytes.size() << " flips still decode\n";
}

}  // namespace
}  // namespace cmaps
