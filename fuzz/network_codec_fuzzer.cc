// Fuzz target of the NETW decoder alone (network/network_codec.h) over the three shapes
// of fuzz_shapes.h: raw section bytes, no container; a decoded network also rebuilds its
// query index, which is run too.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "cmaps/network/network_codec.h"
#include "fuzz_shapes.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  (void)cmaps::DecodeNetwork(std::string_view(reinterpret_cast<const char*>(data), size),
                             cmaps::fuzz::FuzzShapes());
  return 0;
}
