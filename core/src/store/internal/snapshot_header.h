// The header and section table of a snapshot of format 2 (store/snapshot_file.h), which
// SnapshotFile::Serialize and the streaming SnapshotWriter both write, so that the two
// write the same bytes.
#ifndef CMAPS_STORE_INTERNAL_SNAPSHOT_HEADER_H_
#define CMAPS_STORE_INTERNAL_SNAPSHOT_HEADER_H_

#include <cstdint>
#include <span>
#include <string>
#include <string_view>

namespace cmaps::store_internal {

// One entry of the section table.
struct SectionHeader {
  std::string_view tag;  // exactly 4 characters
  uint32_t version = 1;
  uint64_t size = 0;
  uint32_t crc = 0;  // Crc32 of the payload
};

// Magic, format version, byte-order mark, count, the table, then the CRC-32 of all of
// it: the bytes before the first payload.
std::string EncodeSnapshotHeader(std::span<const SectionHeader> sections);

// EncodeSnapshotHeader(...).size() for `count` sections.
uint64_t SnapshotHeaderSize(uint64_t count);

}  // namespace cmaps::store_internal

#endif  // CMAPS_STORE_INTERNAL_SNAPSHOT_HEADER_H_
