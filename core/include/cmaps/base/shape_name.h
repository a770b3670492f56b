// The one rule for shape names, wherever a name comes from (a mesh file's stem in
// `cmaps build`, an uploaded file name at the server, a snapshot): every name must be
// writable unquoted as a CSV field (exports, initial maps, --pairs) and as one line of
// a message, and must read back as itself after the CSV readers trim fields.
//
// A valid name is 1 to kMaxShapeNameBytes bytes of UTF-8 with no control character
// (bytes 0x00-0x1f and 0x7f: NUL, tab, line breaks, escapes), no comma, no double
// quote, and no space at either end.
#ifndef CMAPS_BASE_SHAPE_NAME_H_
#define CMAPS_BASE_SHAPE_NAME_H_

#include <cstddef>

#include "absl/status/status.h"
#include "absl/strings/string_view.h"

namespace cmaps {

inline constexpr size_t kMaxShapeNameBytes = 255;  // a file name's limit on Linux

// OK, or InvalidArgument "shape name '...' <what is wrong>; shape names ...".
absl::Status CheckShapeName(absl::string_view name);

}  // namespace cmaps

#endif  // CMAPS_BASE_SHAPE_NAME_H_
