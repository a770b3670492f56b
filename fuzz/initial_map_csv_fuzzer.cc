// Fuzz target of the initial-map CSV reader (maps/initial_map_csv.h) over the three
// shapes of fuzz_shapes.h: ParseInitialMapsCsv, then, when it succeeds, the model graph
// built from the same bytes (ParseModelGraphCsv).
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include "cmaps/maps/initial_map_csv.h"
#include "fuzz_shapes.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  cmaps::InitialMapCsvOptions options;
  options.max_rows = 1 << 16;
  std::istringstream maps_in(bytes);
  if (!cmaps::ParseInitialMapsCsv(maps_in, cmaps::fuzz::FuzzShapes(), options).ok()) {
    return 0;
  }
  std::istringstream graph_in(bytes);
  (void)cmaps::ParseModelGraphCsv(graph_in, "fuzz", cmaps::fuzz::FuzzShapes(), options);
  return 0;
}
