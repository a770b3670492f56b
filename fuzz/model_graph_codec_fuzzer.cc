// Fuzz target of the INIT decoder alone (store/model_graph_codec.h) over the three shapes
// of fuzz_shapes.h: raw section bytes, no container.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "cmaps/store/model_graph_codec.h"
#include "fuzz_shapes.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  (void)cmaps::DecodeModelGraph(
      std::string_view(reinterpret_cast<const char*>(data), size),
      cmaps::fuzz::FuzzShapes());
  return 0;
}
