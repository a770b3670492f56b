// The served version the request fuzzer (server_requests_fuzzer.cc) answers from: the
// three shapes of fuzz_shapes.h, their initial maps (FuzzInitialMapsCsv) and the network
// BuildMaps makes of them, as a server::LoadedVersion (version 1 of "fuzz"). Built in
// code once per process, so the target needs no file and no server.
#ifndef CMAPS_FUZZ_FUZZ_VERSION_H_
#define CMAPS_FUZZ_FUZZ_VERSION_H_

#include "absl/status/statusor.h"
#include "loaded_version.h"

namespace cmaps::fuzz {

// The version, or why it could not be built (a seed writer reports it; the fuzz target
// aborts, since every input would be meaningless).
absl::StatusOr<const server::LoadedVersion*> FuzzVersion();

}  // namespace cmaps::fuzz

#endif  // CMAPS_FUZZ_FUZZ_VERSION_H_
