#include "cmaps/store/snapshot_file.h"

#include <array>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <system_error>

#include "absl/strings/str_cat.h"
#include "cmaps/base/atomic_file.h"
#include "cmaps/base/file_error.h"
#include "cmaps/store/byte_io.h"

namespace cmaps {
namespace {

constexpr std::string_view kMagic = "CMAPSNAP";
constexpr size_t kTagSize = 4;

std::array<uint32_t, 256> MakeCrcTable() {
  std::array<uint32_t, 256> table{};
  for (uint32_t n = 0; n < 256; ++n) {
    uint32_t c = n;
    for (int k = 0; k < 8; ++k) c = (c & 1U) ? 0xEDB88320U ^ (c >> 1) : c >> 1;
    table[n] = c;
  }
  return table;
}

}  // namespace

uint32_t Crc32(std::string_view bytes, uint32_t crc) {
  static const std::array<uint32_t, 256> kTable = MakeCrcTable();
  crc = ~crc;
  for (const char ch : bytes) {
    crc = kTable[(crc ^ static_cast<uint8_t>(ch)) & 0xFFU] ^ (crc >> 8);
  }
  return ~crc;
}

void SnapshotFile::SetSection(std::string_view tag, std::string payload) {
  sections_[std::string(tag)] = std::move(payload);
}

const std::string* SnapshotFile::FindSection(std::string_view tag) const {
  const auto it = sections_.find(tag);
  return it == sections_.end() ? nullptr : &it->second;
}

std::string SnapshotFile::Serialize() const {
  ByteWriter out;
  out.PutArray(kMagic.data(), kMagic.size());
  out.Put<uint32_t>(kSnapshotFormatVersion);
  out.Put<uint32_t>(static_cast<uint32_t>(sections_.size()));
  for (const auto& [tag, payload] : sections_) {
    out.PutArray(tag.data(), kTagSize);
    out.Put<uint64_t>(payload.size());
    out.Put<uint32_t>(Crc32(payload));
    out.PutArray(payload.data(), payload.size());
  }
  std::string bytes = out.Release();
  const uint32_t trailer = Crc32(bytes);
  bytes.append(reinterpret_cast<const char*>(&trailer), sizeof(trailer));
  return bytes;
}

absl::StatusOr<SnapshotFile> SnapshotFile::Parse(std::string_view bytes) {
  if (bytes.size() < kMagic.size() + 12 || bytes.substr(0, kMagic.size()) != kMagic) {
    return absl::InvalidArgumentError("not a cmaps snapshot (bad magic)");
  }
  uint32_t trailer;
  std::memcpy(&trailer, bytes.data() + bytes.size() - sizeof(trailer), sizeof(trailer));
  const std::string_view body = bytes.substr(0, bytes.size() - sizeof(trailer));
  if (Crc32(body) != trailer) {
    return absl::DataLossError("snapshot checksum mismatch (truncated or corrupt file)");
  }
  ByteReader in(body.substr(kMagic.size()));
  const absl::StatusOr<uint32_t> version = in.Get<uint32_t>();
  const absl::StatusOr<uint32_t> count = in.Get<uint32_t>();
  if (!version.ok() || !count.ok())
    return absl::DataLossError("snapshot header truncated");
  if (*version != kSnapshotFormatVersion) {
    return absl::InvalidArgumentError(absl::StrCat("snapshot format version ", *version,
                                                   " is not supported (this build reads ",
                                                   kSnapshotFormatVersion, ")"));
  }
  SnapshotFile file;
  for (uint32_t i = 0; i < *count; ++i) {
    std::vector<char> tag;
    absl::Status status = in.GetArray(kTagSize, &tag);
    const absl::StatusOr<uint64_t> size = in.Get<uint64_t>();
    const absl::StatusOr<uint32_t> crc = in.Get<uint32_t>();
    if (!status.ok() || !size.ok() || !crc.ok()) {
      return absl::DataLossError(
          absl::StrCat("snapshot section ", i, " header truncated"));
    }
    std::vector<char> payload;
    status = in.GetArray(*size, &payload);
    if (!status.ok()) {
      return absl::DataLossError(absl::StrCat("snapshot section ", i, " truncated"));
    }
    std::string data(payload.begin(), payload.end());
    const std::string name(tag.begin(), tag.end());
    if (Crc32(data) != *crc) {
      return absl::DataLossError(absl::StrCat("snapshot section ", name, " corrupt"));
    }
    file.SetSection(name, std::move(data));
  }
  if (in.remaining() != 0) return absl::DataLossError("snapshot has trailing bytes");
  return file;
}

absl::Status SnapshotFile::WriteAtomically(const std::filesystem::path& path) const {
  return WriteFileAtomically(path, Serialize());
}

absl::StatusOr<SnapshotFile> SnapshotFile::Read(const std::filesystem::path& path,
                                                uint64_t max_bytes) {
  std::error_code error;
  const uint64_t size = std::filesystem::file_size(path, error);
  if (error) {
    return FileError("open", path.string(), error);
  }
  if (size > max_bytes) {
    return absl::ResourceExhaustedError(absl::StrCat(
        path.string(), " is ", size, " bytes, over the limit of ", max_bytes));
  }
  std::ifstream stream(path, std::ios::binary);
  if (!stream) return OpenError(path);
  std::string bytes(size, '\0');
  if (!stream.read(bytes.data(), static_cast<std::streamsize>(size))) {
    return absl::DataLossError(absl::StrCat("cannot read ", path.string()));
  }
  absl::StatusOr<SnapshotFile> file = Parse(bytes);
  if (!file.ok()) {
    return absl::Status(file.status().code(),
                        absl::StrCat(path.string(), ": ", file.status().message()));
  }
  return file;
}

}  // namespace cmaps
