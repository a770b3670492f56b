#include "cmaps/store/snapshot_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstring>
#include <memory>
#include <set>
#include <vector>

#include "absl/strings/str_cat.h"
#include "cmaps/base/atomic_file.h"
#include "cmaps/base/file_error.h"
#include "cmaps/base/input_file.h"
#include "cmaps/base/status_macros.h"
#include "cmaps/store/byte_io.h"
#include "cmaps/store/snapshot_writer.h"
#include "store/internal/snapshot_header.h"

namespace cmaps {
namespace {

constexpr std::string_view kMagic = "CMAPSNAP";
constexpr size_t kTagSize = 4;
// Written as a little-endian u32: a file of the other byte order reads 0x04030201.
constexpr uint32_t kByteOrderMark = 0x01020304;
// Format 1: magic, version, count; format 2 adds the byte-order mark.
constexpr uint64_t kHeaderSizeV1 = 16;
constexpr uint64_t kHeaderSizeV2 = 20;
constexpr uint64_t kSectionHeaderSizeV1 = 16;  // tag, u64 size, u32 CRC
constexpr uint64_t kTableEntrySizeV2 = 20;     // tag, u32 version, u64 size, u32 CRC
constexpr uint64_t kCrcSize = 4;
// The IEEE 802.3 polynomial, bits reflected (x^0 is the top bit), as the CRC uses it.
constexpr uint32_t kCrcPolynomial = 0xEDB88320U;

std::array<uint32_t, 256> MakeCrcTable() {
  std::array<uint32_t, 256> table{};
  for (uint32_t n = 0; n < 256; ++n) {
    uint32_t c = n;
    for (int k = 0; k < 8; ++k) c = (c & 1U) ? kCrcPolynomial ^ (c >> 1) : c >> 1;
    table[n] = c;
  }
  return table;
}

// The product of two polynomials modulo the CRC polynomial, in the CRC's reflected
// representation (as zlib's multmodp).
uint32_t MultiplyModPolynomial(uint32_t a, uint32_t b) {
  uint32_t product = 0;
  for (uint32_t bit = 1U << 31; bit != 0; bit >>= 1) {
    if (a & bit) product ^= b;
    b = (b & 1U) ? (b >> 1) ^ kCrcPolynomial : b >> 1;
  }
  return product;
}

// x^(8 n) modulo the CRC polynomial: what appending n zero bytes does to a CRC's
// register, by repeated squaring of x^8.
uint32_t ShiftByBytes(uint64_t n) {
  uint32_t power = 1U << 31;   // x^0
  uint32_t square = 1U << 23;  // x^8
  for (; n != 0; n >>= 1) {
    if (n & 1U) power = MultiplyModPolynomial(power, square);
    square = MultiplyModPolynomial(square, square);
  }
  return power;
}

// Random access to a snapshot's bytes, in memory or in a file, so that one parser
// serves Parse and Read and a file is read only where its checked layout says.
class ByteSource {
 public:
  virtual ~ByteSource() = default;
  virtual uint64_t size() const = 0;
  // Exactly `n` bytes at `offset`; the caller has checked offset + n <= size().
  virtual absl::Status ReadAt(uint64_t offset, size_t n, char* out) const = 0;

  absl::StatusOr<std::string> Bytes(uint64_t offset, uint64_t n) const {
    std::string bytes(n, '\0');
    CMAPS_RETURN_IF_ERROR(ReadAt(offset, n, bytes.data()));
    return bytes;
  }
};

class BufferSource : public ByteSource {
 public:
  explicit BufferSource(std::string_view bytes) : bytes_(bytes) {}
  uint64_t size() const override { return bytes_.size(); }
  absl::Status ReadAt(uint64_t offset, size_t n, char* out) const override {
    if (n > 0) std::memcpy(out, bytes_.data() + offset, n);
    return absl::OkStatus();
  }

 private:
  std::string_view bytes_;
};

class FileSource : public ByteSource {
 public:
  static absl::StatusOr<std::unique_ptr<FileSource>> Open(
      const std::filesystem::path& path) {
    // A FIFO or a device is refused here, before anything waits on it.
    CMAPS_ASSIGN_OR_RETURN(InputFile file, InputFile::Open(path));
    return std::unique_ptr<FileSource>(new FileSource(std::move(file)));
  }
  uint64_t size() const override { return file_.size(); }
  absl::Status ReadAt(uint64_t offset, size_t n, char* out) const override {
    while (n > 0) {
      const ssize_t got = ::pread(file_.fd(), out, n, static_cast<off_t>(offset));
      if (got < 0 && errno == EINTR) continue;
      if (got < 0) return FileError("read", file_.name(), errno);
      if (got == 0) return absl::DataLossError("the file shrank while it was read");
      out += got;
      n -= static_cast<size_t>(got);
      offset += static_cast<uint64_t>(got);
    }
    return absl::OkStatus();
  }

 private:
  explicit FileSource(InputFile file) : file_(std::move(file)) {}
  InputFile file_;
};

// Where a section lies in the file, as its header or table entry claims (checked
// against the file's size before any payload is read).
struct SectionEntry {
  std::string tag;
  uint32_t version = 1;
  uint64_t offset = 0;
  uint64_t size = 0;
  uint32_t crc = 0;
};

absl::Status Truncated(absl::string_view what) {
  return absl::DataLossError(absl::StrCat("snapshot ", what, " truncated"));
}

template <typename T>
T Load(const std::string& bytes, size_t at) {
  T value;
  std::memcpy(&value, bytes.data() + at, sizeof(T));
  return value;
}

absl::Status CheckUniqueTag(const std::string& tag, std::set<std::string>& seen) {
  if (!seen.insert(tag).second) {
    return absl::DataLossError(absl::StrCat("snapshot section ", tag, " appears twice"));
  }
  return absl::OkStatus();
}

// Format 1: each section's header sits before its payload; walk them, checking each
// claimed size against what is left of the file before skipping to the next.
absl::StatusOr<std::vector<SectionEntry>> ReadLayoutV1(const ByteSource& source) {
  const uint64_t end = source.size() - kCrcSize;
  CMAPS_ASSIGN_OR_RETURN(const std::string header, source.Bytes(0, kHeaderSizeV1));
  const uint32_t count = Load<uint32_t>(header, 12);
  std::vector<SectionEntry> entries;
  std::set<std::string> seen;
  uint64_t at = kHeaderSizeV1;
  for (uint32_t i = 0; i < count; ++i) {
    if (end - at < kSectionHeaderSizeV1) {
      return Truncated(absl::StrCat("section ", i, " header"));
    }
    CMAPS_ASSIGN_OR_RETURN(const std::string raw, source.Bytes(at, kSectionHeaderSizeV1));
    SectionEntry entry;
    entry.tag = raw.substr(0, kTagSize);
    entry.size = Load<uint64_t>(raw, 4);
    entry.crc = Load<uint32_t>(raw, 12);
    entry.offset = at + kSectionHeaderSizeV1;
    if (entry.size > end - entry.offset) return Truncated(absl::StrCat("section ", i));
    CMAPS_RETURN_IF_ERROR(CheckUniqueTag(entry.tag, seen));
    at = entry.offset + entry.size;
    entries.push_back(std::move(entry));
  }
  if (at != end) return absl::DataLossError("snapshot has trailing bytes");
  return entries;
}

// Format 2: the header and the whole table come first, under their own CRC; the
// payloads must tile the rest of the file exactly.
absl::StatusOr<std::vector<SectionEntry>> ReadLayoutV2(const ByteSource& source) {
  const uint64_t file_size = source.size();
  if (file_size < kHeaderSizeV2 + 2 * kCrcSize) return Truncated("header");
  CMAPS_ASSIGN_OR_RETURN(const std::string header, source.Bytes(0, kHeaderSizeV2));
  const uint32_t byte_order = Load<uint32_t>(header, 12);
  if (byte_order != kByteOrderMark) {
    return absl::DataLossError(absl::StrCat(
        "snapshot byte-order mark is ", absl::Hex(byte_order), ", not ",
        absl::Hex(kByteOrderMark), " (another byte order, or a corrupt header)"));
  }
  const uint64_t count = Load<uint32_t>(header, 16);
  const uint64_t table_size = count * kTableEntrySizeV2;
  if (table_size > file_size - kHeaderSizeV2 - 2 * kCrcSize) {
    return Truncated(absl::StrCat("section table (", count, " sections)"));
  }
  CMAPS_ASSIGN_OR_RETURN(const std::string table,
                         source.Bytes(kHeaderSizeV2, table_size + kCrcSize));
  if (Crc32(table.substr(0, table_size), Crc32(header)) !=
      Load<uint32_t>(table, table_size)) {
    return absl::DataLossError("snapshot header checksum mismatch (corrupt file)");
  }
  const uint64_t end = file_size - kCrcSize;
  std::vector<SectionEntry> entries;
  std::set<std::string> seen;
  uint64_t at = kHeaderSizeV2 + table_size + kCrcSize;
  for (uint64_t i = 0; i < count; ++i) {
    const size_t base = i * kTableEntrySizeV2;
    SectionEntry entry;
    entry.tag = table.substr(base, kTagSize);
    entry.version = Load<uint32_t>(table, base + 4);
    entry.size = Load<uint64_t>(table, base + 8);
    entry.crc = Load<uint32_t>(table, base + 16);
    entry.offset = at;
    CMAPS_RETURN_IF_ERROR(CheckUniqueTag(entry.tag, seen));
    if (entry.size > end - at) {
      return absl::DataLossError(absl::StrCat("snapshot section ", entry.tag, " claims ",
                                              entry.size, " bytes, more than the ",
                                              end - at, " left in the file"));
    }
    at += entry.size;
    entries.push_back(std::move(entry));
  }
  if (at != end) {
    return absl::DataLossError(absl::StrCat("snapshot sections end at byte ", at,
                                            " but the file has ", file_size));
  }
  return entries;
}

absl::StatusOr<std::vector<SectionEntry>> ReadLayout(const ByteSource& source) {
  const uint64_t size = source.size();
  if (size == 0) return absl::InvalidArgumentError("empty file, not a cmaps snapshot");
  CMAPS_ASSIGN_OR_RETURN(const std::string prefix,
                         source.Bytes(0, std::min<uint64_t>(size, kMagic.size())));
  if (prefix != kMagic.substr(0, prefix.size())) {
    return absl::InvalidArgumentError("not a cmaps snapshot (bad magic)");
  }
  if (size < kHeaderSizeV1 + kCrcSize) return Truncated("header");
  CMAPS_ASSIGN_OR_RETURN(const std::string version_bytes, source.Bytes(kMagic.size(), 4));
  const uint32_t version = Load<uint32_t>(version_bytes, 0);
  if (version == 1) return ReadLayoutV1(source);
  if (version == 2) return ReadLayoutV2(source);
  return absl::InvalidArgumentError(absl::StrCat(
      "snapshot format version ", version, " is not supported (this build reads 1 to ",
      kSnapshotFormatVersion, ")"));
}

// Reads the payloads of a checked layout, each against its CRC, and the whole file
// against the trailer.
absl::StatusOr<SnapshotFile> ReadSections(const ByteSource& source,
                                          const std::vector<SectionEntry>& entries) {
  SnapshotFile file;
  uint32_t crc = 0;
  uint64_t cursor = 0;
  for (const SectionEntry& entry : entries) {
    CMAPS_ASSIGN_OR_RETURN(const std::string headers,
                           source.Bytes(cursor, entry.offset - cursor));
    CMAPS_ASSIGN_OR_RETURN(std::string payload, source.Bytes(entry.offset, entry.size));
    if (Crc32(payload) != entry.crc) {
      return absl::DataLossError(
          absl::StrCat("snapshot section ", entry.tag, " corrupt"));
    }
    crc = Crc32(payload, Crc32(headers, crc));
    cursor = entry.offset + entry.size;
    file.SetSection(entry.tag, std::move(payload), entry.version);
  }
  const uint64_t end = source.size() - kCrcSize;
  CMAPS_ASSIGN_OR_RETURN(const std::string rest, source.Bytes(cursor, end - cursor));
  CMAPS_ASSIGN_OR_RETURN(const std::string trailer, source.Bytes(end, kCrcSize));
  if (Crc32(rest, crc) != Load<uint32_t>(trailer, 0)) {
    return absl::DataLossError("snapshot checksum mismatch (truncated or corrupt file)");
  }
  return file;
}

absl::StatusOr<SnapshotFile> ParseSource(const ByteSource& source) {
  CMAPS_ASSIGN_OR_RETURN(const std::vector<SectionEntry> entries, ReadLayout(source));
  return ReadSections(source, entries);
}

}  // namespace

namespace store_internal {

uint64_t SnapshotHeaderSize(uint64_t count) {
  return kHeaderSizeV2 + count * kTableEntrySizeV2 + kCrcSize;
}

std::string EncodeSnapshotHeader(std::span<const SectionHeader> sections) {
  ByteWriter out;
  out.PutArray(kMagic.data(), kMagic.size());
  out.Put<uint32_t>(kSnapshotFormatVersion);
  out.Put<uint32_t>(kByteOrderMark);
  out.Put<uint32_t>(static_cast<uint32_t>(sections.size()));
  for (const SectionHeader& section : sections) {
    out.PutArray(section.tag.data(), kTagSize);
    out.Put<uint32_t>(section.version);
    out.Put<uint64_t>(section.size);
    out.Put<uint32_t>(section.crc);
  }
  out.Put<uint32_t>(Crc32(out.bytes()));
  return out.Release();
}

}  // namespace store_internal

uint32_t Crc32(std::string_view bytes, uint32_t crc) {
  static const std::array<uint32_t, 256> kTable = MakeCrcTable();
  crc = ~crc;
  for (const char ch : bytes) {
    crc = kTable[(crc ^ static_cast<uint8_t>(ch)) & 0xFFU] ^ (crc >> 8);
  }
  return ~crc;
}

uint32_t Crc32Combine(uint32_t crc_a, uint32_t crc_b, uint64_t size_b) {
  return MultiplyModPolynomial(ShiftByBytes(size_b), crc_a) ^ crc_b;
}

void SnapshotFile::SetSection(std::string_view tag, std::string payload,
                              uint32_t version) {
  sections_[std::string(tag)] = std::move(payload);
  versions_[std::string(tag)] = version;
}

const std::string* SnapshotFile::FindSection(std::string_view tag) const {
  const auto it = sections_.find(tag);
  return it == sections_.end() ? nullptr : &it->second;
}

uint32_t SnapshotFile::SectionVersion(std::string_view tag) const {
  const auto it = versions_.find(tag);
  return it == versions_.end() ? 0 : it->second;
}

absl::StatusOr<const std::string*> SnapshotFile::SupportedSection(
    std::string_view tag, uint32_t supported_version) const {
  const uint32_t version = SectionVersion(tag);
  if (version > supported_version) {
    return absl::InvalidArgumentError(absl::StrCat(
        "snapshot section ", absl::string_view(tag.data(), tag.size()), " has version ",
        version, "; this build reads up to ", supported_version));
  }
  return FindSection(tag);
}

std::string SnapshotFile::Serialize() const {
  std::vector<store_internal::SectionHeader> headers;
  for (const auto& [tag, payload] : sections_) {
    headers.push_back({tag, SectionVersion(tag), payload.size(), Crc32(payload)});
  }
  std::string bytes = store_internal::EncodeSnapshotHeader(headers);
  uint64_t size = bytes.size() + kCrcSize;
  for (const auto& [tag, payload] : sections_) size += payload.size();
  bytes.reserve(size);
  for (const auto& [tag, payload] : sections_) bytes.append(payload);
  const uint32_t trailer = Crc32(bytes);
  bytes.append(reinterpret_cast<const char*>(&trailer), sizeof(trailer));
  return bytes;
}

absl::StatusOr<SnapshotFile> SnapshotFile::Parse(std::string_view bytes) {
  return ParseSource(BufferSource(bytes));
}

absl::Status SnapshotFile::WriteAtomically(const std::filesystem::path& path) const {
  std::vector<SnapshotWriter::Section> order;
  for (const auto& [tag, payload] : sections_)
    order.push_back({tag, SectionVersion(tag)});
  CMAPS_ASSIGN_OR_RETURN(SnapshotWriter out, SnapshotWriter::Create(path, order));
  for (const auto& [tag, payload] : sections_) {
    CMAPS_RETURN_IF_ERROR(out.BeginSection(tag));
    CMAPS_RETURN_IF_ERROR(out.Append(payload));
  }
  return out.Commit();
}

absl::StatusOr<SnapshotFile> SnapshotFile::Read(const std::filesystem::path& path,
                                                uint64_t max_bytes) {
  CMAPS_ASSIGN_OR_RETURN(const std::unique_ptr<FileSource> source,
                         FileSource::Open(path));
  if (source->size() > max_bytes) {
    return absl::ResourceExhaustedError(absl::StrCat(
        path.string(), " is ", source->size(), " bytes, over the limit of ", max_bytes));
  }
  absl::StatusOr<SnapshotFile> file = ParseSource(*source);
  if (!file.ok()) {
    return absl::Status(file.status().code(),
                        absl::StrCat(path.string(), ": ", file.status().message()));
  }
  return file;
}

}  // namespace cmaps
