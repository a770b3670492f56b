// Fuzz target of the --pairs file of `cmaps export` (client/pair_list.h): ParsePairList
// over the shape names "a", "b", "c" of fuzz_shapes.h.
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include "pair_list.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  const auto find_shape = [](absl::string_view name) {
    if (name.size() != 1 || name[0] < 'a' || name[0] > 'c') return -1;
    return name[0] - 'a';
  };
  (void)cmaps::cli::ParsePairList(in, "fuzz", find_shape);
  return 0;
}
