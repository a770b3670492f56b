// Fuzz target of the snapshot container (store/snapshot_file.h) as bytes come: Parse,
// then the sections' decoders (pipeline/snapshot_conversion.h, FromSnapshot) when the
// checksums happen to hold. snapshot_sections_fuzzer reaches the decoders more often.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "cmaps/pipeline/build_pipeline.h"
#include "cmaps/pipeline/snapshot_conversion.h"
#include "cmaps/store/snapshot_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  const absl::StatusOr<cmaps::SnapshotFile> file = cmaps::SnapshotFile::Parse(bytes);
  if (file.ok()) (void)cmaps::FromSnapshot(*file);
  return 0;
}
