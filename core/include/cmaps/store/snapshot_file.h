// The container of every cmaps file: a versioned sequence of tagged sections, each
// with its own CRC-32, written atomically (temp file, fsync, rename, fsync of the
// directory) so a crash at any moment leaves either the old file or the new one.
//
// Layout (little endian), documented in docs/SNAPSHOT.md:
//   magic "CMAPSNAP" (8 bytes) | u32 format version | u32 section count
//   per section: 4-byte tag | u64 payload size | u32 CRC-32 of payload | payload
//   trailer: u32 CRC-32 of everything before it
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

inline constexpr uint32_t kSnapshotFormatVersion = 1;

// CRC-32 (IEEE 802.3 polynomial, as zlib's crc32).
uint32_t Crc32(std::string_view bytes, uint32_t crc = 0);

class SnapshotFile {
 public:
  // Tags are exactly 4 characters; adding a tag twice replaces it.
  void SetSection(std::string_view tag, std::string payload);
  // nullptr when absent.
  const std::string* FindSection(std::string_view tag) const;
  const std::map<std::string, std::string, std::less<>>& sections() const {
    return sections_;
  }

  std::string Serialize() const;
  // Refuses (DataLoss / InvalidArgument, never a crash) bad magic, an unknown
  // version, a truncated file, a size that does not fit and a checksum mismatch.
  static absl::StatusOr<SnapshotFile> Parse(std::string_view bytes);

  absl::Status WriteAtomically(const std::filesystem::path& path) const;
  // `max_bytes` bounds what is read into memory (ResourceExhausted beyond it); a file
  // that cannot be opened gives base/file_error.h's codes (NotFound when absent).
  static absl::StatusOr<SnapshotFile> Read(const std::filesystem::path& path,
                                           uint64_t max_bytes = uint64_t{16} << 30);

 private:
  std::map<std::string, std::string, std::less<>> sections_;
};

}  // namespace cmaps

#endif  // CMAPS_STORE_SNAPSHOT_FILE_H_
