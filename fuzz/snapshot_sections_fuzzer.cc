// Fuzz target of every section decoder (SHPS, INIT, NETW, DENS) through FromSnapshot,
// fed snapshots whose checksums are valid: the input is a format-2 snapshot whose CRCs
// are recomputed (with_valid_checksums.h) before it is parsed, so that mutations reach
// the decoders instead of stopping at a checksum.
#include <cstddef>
#include <cstdint>
#include <string>

#include "cmaps/pipeline/build_pipeline.h"
#include "cmaps/pipeline/snapshot_conversion.h"
#include "cmaps/store/snapshot_file.h"
#include "with_valid_checksums.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string bytes = cmaps::fuzz::WithValidChecksums(
      std::string_view(reinterpret_cast<const char*>(data), size));
  const absl::StatusOr<cmaps::SnapshotFile> file = cmaps::SnapshotFile::Parse(bytes);
  if (file.ok()) (void)cmaps::FromSnapshot(*file);
  return 0;
}
