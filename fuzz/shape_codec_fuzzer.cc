// Fuzz target of the SHPS decoder alone (store/shape_codec.h), which every other
// section's decoder depends on: raw section bytes, no container.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "cmaps/store/shape_codec.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  (void)cmaps::DecodeShapes(std::string_view(reinterpret_cast<const char*>(data), size));
  return 0;
}
