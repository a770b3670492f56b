// For fuzzing the section decoders: a copy of a format-2 snapshot (store/snapshot_file.h)
// with its header, section and trailer CRCs recomputed, where its table fits in the
// bytes; other bytes are returned unchanged.
#ifndef CMAPS_FUZZ_WITH_VALID_CHECKSUMS_H_
#define CMAPS_FUZZ_WITH_VALID_CHECKSUMS_H_

#include <string>
#include <string_view>

namespace cmaps::fuzz {

std::string WithValidChecksums(std::string_view bytes);

}  // namespace cmaps::fuzz

#endif  // CMAPS_FUZZ_WITH_VALID_CHECKSUMS_H_
