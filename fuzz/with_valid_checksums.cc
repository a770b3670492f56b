#include "with_valid_checksums.h"

#include <cstdint>
#include <cstring>

#include "cmaps/store/snapshot_file.h"

namespace cmaps::fuzz {
namespace {

constexpr size_t kHeader = 20;  // magic, version, byte-order mark, count
constexpr size_t kEntry = 20;   // tag, version, size, CRC

template <typename T>
T Load(const std::string& bytes, size_t at) {
  T value;
  std::memcpy(&value, bytes.data() + at, sizeof(T));
  return value;
}

void Store(std::string& bytes, size_t at, uint32_t value) {
  std::memcpy(bytes.data() + at, &value, sizeof(value));
}

}  // namespace

std::string WithValidChecksums(std::string_view input) {
  std::string bytes(input);
  if (bytes.size() < kHeader + 8) return bytes;
  const uint64_t count = Load<uint32_t>(bytes, 16);
  const uint64_t table_end = kHeader + count * kEntry;
  if (table_end + 8 > bytes.size()) return bytes;
  uint64_t at = table_end + 4;
  for (uint64_t i = 0; i < count; ++i) {
    const size_t entry = kHeader + i * kEntry;
    const uint64_t size = Load<uint64_t>(bytes, entry + 8);
    if (size > bytes.size() - 4 - at) break;  // the reader refuses it anyway
    Store(bytes, entry + 16, Crc32(std::string_view(bytes).substr(at, size)));
    at += size;
  }
  Store(bytes, table_end, Crc32(std::string_view(bytes).substr(0, table_end)));
  Store(bytes, bytes.size() - 4,
        Crc32(std::string_view(bytes).substr(0, bytes.size() - 4)));
  return bytes;
}

}  // namespace cmaps::fuzz
