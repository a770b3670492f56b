// The body of a PLY file: every element's records in header order, whatever the
// encoding, bounds-checked. A reader says which properties it takes and receives the
// records one at a time; everything else is skipped, but checked all the same (every
// record must be there, and nothing after the last), so that the mesh reader and the
// vertex property reader refuse exactly the same files.
#ifndef CMAPS_MESH_INTERNAL_PLY_BODY_H_
#define CMAPS_MESH_INTERNAL_PLY_BODY_H_

#include <cstdint>

#include "absl/status/status.h"
#include "absl/strings/string_view.h"
#include "absl/types/span.h"
#include "mesh/internal/ply_header.h"

namespace cmaps::mesh_internal {

// What a reader takes from one property. kList is for lists of an integer type only
// (their items are read as integers, exactly); at most one list per element.
enum class PlyUse { kSkip, kScalar, kList };

// One record as read.
struct PlyRecord {
  absl::Span<const double> scalars;  // by property index; only kScalar ones are set
  absl::Span<const int64_t> list;    // the items of the kList property, if any
};

class PlyRecordSink {
 public:
  virtual ~PlyRecordSink() = default;
  // Asked once per property of every element, before its first record.
  virtual PlyUse Use(int element, int property) const = 0;
  // Record `index` of element `element`; an error stops the read.
  virtual absl::Status Take(int element, int64_t index, const PlyRecord& record) = 0;
};

// Before anything is allocated from the header's counts: InvalidArgument if an ascii
// body holds a NUL byte, or if the declared records cannot fit in the body, e.g.
// "header declares 2147483648 vertices but the file can hold at most 4" (elements
// "vertex" and "face" are counted as "vertices" and "faces", others as records).
absl::Status CheckPlyBody(const PlyHeader& header, absl::string_view data);

// Reads the body of `data` (the whole file), record by record, into `sink`. Errors
// name the element, the record and, for ascii, the line, without the file name.
absl::Status ReadPlyBody(const PlyHeader& header, absl::string_view data,
                         PlyRecordSink* sink);

}  // namespace cmaps::mesh_internal

#endif  // CMAPS_MESH_INTERNAL_PLY_BODY_H_
