// Little-endian binary encoding with bounds checks, used by the snapshot format.
// A reader never trusts a length it reads: every count is checked against the bytes
// that remain before anything is allocated from it.
#ifndef CMAPS_STORE_BYTE_IO_H_
#define CMAPS_STORE_BYTE_IO_H_

#include <bit>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"

namespace cmaps {

// Values are copied byte for byte, so the encoding is the machine's: refuse to build
// where that is not little endian (the snapshot also carries a byte-order mark).
static_assert(std::endian::native == std::endian::little,
              "the snapshot encoding assumes a little-endian machine");

class ByteWriter {
 public:
  template <typename T>
  void Put(T value) {
    static_assert(std::is_arithmetic_v<T>);
    const size_t at = bytes_.size();
    bytes_.resize(at + sizeof(T));
    std::memcpy(bytes_.data() + at, &value, sizeof(T));
  }
  template <typename T>
  void PutVector(const std::vector<T>& values) {
    Put<uint64_t>(values.size());
    PutArray(values.data(), values.size());
  }
  template <typename T>
  void PutArray(const T* values, size_t count) {
    static_assert(std::is_arithmetic_v<T>);
    const size_t at = bytes_.size();
    bytes_.resize(at + count * sizeof(T));
    if (count > 0) std::memcpy(bytes_.data() + at, values, count * sizeof(T));
  }
  void PutString(std::string_view s) {
    Put<uint64_t>(s.size());
    bytes_.append(s.data(), s.size());
  }
  const std::string& bytes() const { return bytes_; }
  std::string Release() { return std::move(bytes_); }

 private:
  std::string bytes_;
};

class ByteReader {
 public:
  explicit ByteReader(std::string_view bytes) : bytes_(bytes) {}

  template <typename T>
  absl::StatusOr<T> Get() {
    static_assert(std::is_arithmetic_v<T>);
    if (remaining() < sizeof(T)) return Truncated();
    T value;
    std::memcpy(&value, bytes_.data() + at_, sizeof(T));
    at_ += sizeof(T);
    return value;
  }
  template <typename T>
  absl::StatusOr<std::vector<T>> GetVector() {
    absl::StatusOr<uint64_t> count = Get<uint64_t>();
    if (!count.ok()) return count.status();
    std::vector<T> values;
    absl::Status status = GetArray(*count, &values);
    if (!status.ok()) return status;
    return values;
  }
  template <typename T>
  absl::Status GetArray(uint64_t count, std::vector<T>* values) {
    static_assert(std::is_arithmetic_v<T>);
    if (count > remaining() / sizeof(T)) return Truncated();
    values->resize(count);
    if (count > 0) std::memcpy(values->data(), bytes_.data() + at_, count * sizeof(T));
    at_ += count * sizeof(T);
    return absl::OkStatus();
  }
  absl::StatusOr<std::string> GetString() {
    absl::StatusOr<uint64_t> size = Get<uint64_t>();
    if (!size.ok()) return size.status();
    if (*size > remaining()) return Truncated();
    std::string s(bytes_.substr(at_, *size));
    at_ += *size;
    return s;
  }
  size_t remaining() const { return bytes_.size() - at_; }

 private:
  static absl::Status Truncated() {
    return absl::DataLossError("record is shorter than its declared contents");
  }
  std::string_view bytes_;
  size_t at_ = 0;
};

}  // namespace cmaps

#endif  // CMAPS_STORE_BYTE_IO_H_
