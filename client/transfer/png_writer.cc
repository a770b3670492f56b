#include "transfer/png_writer.h"

#include <zlib.h>

#include "absl/strings/str_cat.h"

namespace cmaps::cli {
namespace {

void AppendBigEndian(uint32_t value, std::string& out) {
  for (int shift = 24; shift >= 0; shift -= 8)
    out.push_back(static_cast<char>((value >> shift) & 0xff));
}

void AppendChunk(absl::string_view type, absl::string_view data, std::string& out) {
  AppendBigEndian(static_cast<uint32_t>(data.size()), out);
  const size_t start = out.size();
  out.append(type.data(), type.size());
  out.append(data.data(), data.size());
  const uLong crc = crc32(0L, reinterpret_cast<const Bytef*>(out.data() + start),
                          static_cast<uInt>(out.size() - start));
  AppendBigEndian(static_cast<uint32_t>(crc), out);
}

}  // namespace

absl::StatusOr<std::string> EncodePng(const std::vector<unsigned char>& rgb, int width,
                                      int height) {
  const size_t row = static_cast<size_t>(width) * 3;
  if (width <= 0 || height <= 0 || rgb.size() != row * height)
    return absl::InvalidArgumentError("EncodePng: size mismatch");
  // Each row starts with its filter type (0: none).
  std::string raw;
  raw.reserve((row + 1) * height);
  for (int y = 0; y < height; ++y) {
    raw.push_back('\0');
    raw.append(reinterpret_cast<const char*>(rgb.data() + y * row), row);
  }
  uLongf packed_size = compressBound(static_cast<uLong>(raw.size()));
  std::string packed(packed_size, '\0');
  if (compress2(reinterpret_cast<Bytef*>(packed.data()), &packed_size,
                reinterpret_cast<const Bytef*>(raw.data()),
                static_cast<uLong>(raw.size()), Z_BEST_COMPRESSION) != Z_OK) {
    return absl::InternalError("zlib failed to compress the picture");
  }
  packed.resize(packed_size);

  std::string png("\x89PNG\r\n\x1a\n", 8);
  std::string header;
  AppendBigEndian(static_cast<uint32_t>(width), header);
  AppendBigEndian(static_cast<uint32_t>(height), header);
  header.append(
      {'\x08', '\x02', '\0', '\0', '\0'});  // 8 bits, RGB, deflate, no interlace
  AppendChunk("IHDR", header, png);
  AppendChunk("IDAT", packed, png);
  AppendChunk("IEND", "", png);
  return png;
}

}  // namespace cmaps::cli
