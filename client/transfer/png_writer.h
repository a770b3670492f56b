// A minimal PNG encoder (8-bit RGB, no interlace) over zlib, so that pictures need no
// image library beyond what gRPC already brings in.
#ifndef CMAPS_CLIENT_TRANSFER_PNG_WRITER_H_
#define CMAPS_CLIENT_TRANSFER_PNG_WRITER_H_

#include <string>
#include <vector>

#include "absl/status/statusor.h"

namespace cmaps::cli {

// `rgb`: height rows of width pixels, 3 bytes each, top row first.
absl::StatusOr<std::string> EncodePng(const std::vector<unsigned char>& rgb, int width,
                                      int height);

}  // namespace cmaps::cli

#endif  // CMAPS_CLIENT_TRANSFER_PNG_WRITER_H_
