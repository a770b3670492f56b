// FillMapChunk, the cut of a map into MapChunks: bytes are counted, so no chunk
// exceeds its limit whatever the ids cost as varints, and the chunks reassemble the map.
#include <gtest/gtest.h>

#include <memory>
#include <random>
#include <string>
#include <vector>

#include "map_stream.h"

namespace cmaps::server {
namespace {

struct Cut {
  std::vector<size_t> chunk_bytes;
  std::vector<int> sources, targets;
};

// Cuts `rows` as MapStream does, with names of 64 characters (the longest allowed).
Cut CutIntoChunks(const MapRows& rows, size_t max_bytes) {
  Cut cut;
  const size_t total = rows.target_vertices->size();
  for (size_t first = 0; first < total;) {
    v1::MapChunk chunk;
    chunk.set_version(~uint64_t{0});
    chunk.set_source(std::string(64, 's'));
    chunk.set_target(std::string(64, 't'));
    chunk.set_level(rows.source_vertices.empty() ? v1::MAP_LEVEL_VERTICES
                                                 : v1::MAP_LEVEL_SAMPLES);
    chunk.set_first_row(static_cast<uint32_t>(first));
    chunk.set_total_rows(static_cast<uint32_t>(total));
    const size_t end = FillMapChunk(rows, first, max_bytes, &chunk);
    EXPECT_GT(end, first);
    if (end == total) chunk.set_last(true);
    cut.chunk_bytes.push_back(chunk.ByteSizeLong());
    cut.sources.insert(cut.sources.end(), chunk.source_vertices().begin(),
                       chunk.source_vertices().end());
    cut.targets.insert(cut.targets.end(), chunk.target_vertices().begin(),
                       chunk.target_vertices().end());
    first = end;
  }
  return cut;
}

// Ids that cost the most bytes: large positive ones (5) and -1 (unmapped, 10).
MapRows ExpensiveRows(size_t count, bool with_sources) {
  std::mt19937 random(7);
  auto targets = std::make_shared<std::vector<int>>(count);
  MapRows rows;
  for (size_t r = 0; r < count; ++r) {
    (*targets)[r] = r % 3 == 0 ? -1 : static_cast<int>(random() >> 1) | (1 << 30);
    if (with_sources) rows.source_vertices.push_back(0x7fffffff - static_cast<int>(r));
  }
  rows.target_vertices = std::move(targets);
  return rows;
}

TEST(MapChunkTest, VertexMapLargerThanOneChunkComesInChunksOfAtMostOneMiB) {
  const MapRows rows = ExpensiveRows(300'000, /*with_sources=*/false);
  const Cut cut = CutIntoChunks(rows, kMaxStreamMessageBytes);
  EXPECT_GT(cut.chunk_bytes.size(), 4u);
  for (const size_t bytes : cut.chunk_bytes) EXPECT_LE(bytes, kMaxStreamMessageBytes);
  EXPECT_EQ(cut.targets, *rows.target_vertices);
  EXPECT_TRUE(cut.sources.empty());
}

TEST(MapChunkTest, SampleMapWithTheCostliestIdsStaysWithinOneMiB) {
  const MapRows rows = ExpensiveRows(200'000, /*with_sources=*/true);
  const Cut cut = CutIntoChunks(rows, kMaxStreamMessageBytes);
  EXPECT_GT(cut.chunk_bytes.size(), 1u);
  for (const size_t bytes : cut.chunk_bytes) EXPECT_LE(bytes, kMaxStreamMessageBytes);
  EXPECT_EQ(cut.sources, rows.source_vertices);
  EXPECT_EQ(cut.targets, *rows.target_vertices);
}

// Where the byte limit binds before the row limit, chunks are cut by bytes and are
// nearly full (within one row of the limit and the fixed overhead).
TEST(MapChunkTest, TheByteLimitBindsBeforeTheRowLimit) {
  const MapRows rows = ExpensiveRows(20'000, /*with_sources=*/true);
  const size_t limit = 4096;
  const Cut cut = CutIntoChunks(rows, limit);
  ASSERT_GT(cut.chunk_bytes.size(), 50u);
  for (size_t c = 0; c + 1 < cut.chunk_bytes.size(); ++c) {
    EXPECT_LE(cut.chunk_bytes[c], limit);
    EXPECT_GE(cut.chunk_bytes[c], limit - 64);
  }
  EXPECT_EQ(cut.targets, *rows.target_vertices);
}

}  // namespace
}  // namespace cmaps::server
