// The container of every cmaps file: a versioned sequence of tagged, versioned sections,
// each with its own CRC-32, written atomically (temp file, fsync, rename, fsync of the
// directory) so a crash at any moment leaves either the old file or the new one.
//
// Layout of format 2 (little endian; format 1, written before, is still read), documented
// in docs/SNAPSHOT.md:
//   magic "CMAPSNAP" (8 bytes) | u32 format version | u32 byte-order mark | u32 count
//   section table, per section: 4-byte tag | u32 section version | u64 size | u32 CRC-32
//   u32 CRC-32 of the header and the table
//   the payloads, in table order
//   trailer: u32 CRC-32 of everything before it
// The header and table come first so that a reader checks every size they claim against
// the file's size and against each other before it allocates or reads a payload.
#ifndef CMAPS_STORE_SNAPSHOT_FILE_H_
#define CMAPS_STORE_SNAPSHOT_FILE_H_

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <string_view>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "cmaps/base/atomic_file.h"

namespace cmaps {

// What Serialize writes. Format 1 (no section versions, headers between the payloads)
// is still read; its sections count as version 1.
inline constexpr uint32_t kSnapshotFormatVersion = 2;

// CRC-32 (IEEE 802.3 polynomial, as zlib's crc32); `crc` continues an earlier one, so
// Crc32(b, Crc32(a)) == Crc32(a + b).
uint32_t Crc32(std::string_view bytes, uint32_t crc = 0);

// Crc32(a + b) from Crc32(a), Crc32(b) and b's size, without b's bytes (as zlib's
// crc32_combine): for writers that checksum parts of a file in another order than the
// file's (store/snapshot_writer.h).
uint32_t Crc32Combine(uint32_t crc_a, uint32_t crc_b, uint64_t size_b);

class SnapshotFile {
 public:
  // Tags are exactly 4 characters; adding a tag twice replaces it. `version` is the
  // version of the section's encoding, which its decoder checks (SupportedSection).
  void SetSection(std::string_view tag, std::string payload, uint32_t version = 1);
  // nullptr when absent.
  const std::string* FindSection(std::string_view tag) const;
  // 0 when absent.
  uint32_t SectionVersion(std::string_view tag) const;
  // FindSection, refusing (InvalidArgument) a section newer than `supported_version`,
  // written by a later build.
  absl::StatusOr<const std::string*> SupportedSection(std::string_view tag,
                                                      uint32_t supported_version) const;
  const std::map<std::string, std::string, std::less<>>& sections() const {
    return sections_;
  }

  std::string Serialize() const;
  // Refuses (DataLoss / InvalidArgument, never a crash) bad magic, an unknown format
  // version, another byte order, a truncated file, sizes that do not add up to the
  // file's, duplicate tags and a checksum mismatch.
  static absl::StatusOr<SnapshotFile> Parse(std::string_view bytes);

  // The bytes of Serialize, written through a SnapshotWriter (store/snapshot_writer.h)
  // without a copy of the whole file in memory.
  absl::Status WriteAtomically(const std::filesystem::path& path) const;
  // Reads the header and the section table first and checks them (as Parse) before
  // reading any payload, so a bad file costs a few small reads whatever its size.
  // `max_bytes` bounds the file's size (ResourceExhausted beyond it); a file that cannot
  // be opened gives base/file_error.h's codes (NotFound when absent).
  static absl::StatusOr<SnapshotFile> Read(const std::filesystem::path& path,
                                           uint64_t max_bytes = uint64_t{16} << 30);

 private:
  std::map<std::string, std::string, std::less<>> sections_;
  std::map<std::string, uint32_t, std::less<>> versions_;
};

}  // namespace cmaps

#endif  // CMAPS_STORE_SNAPSHOT_FILE_H_
