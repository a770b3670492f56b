// Collects what a format reader parses: vertices (checked finite), faces (checked,
// fan-triangulated) and the loader's counters, under MeshLoadOptions' limits. Readers
// report errors without the file name; LoadMesh adds it.
#ifndef CMAPS_MESH_INTERNAL_MESH_BUILDER_H_
#define CMAPS_MESH_INTERNAL_MESH_BUILDER_H_

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/string_view.h"
#include "absl/types/span.h"
#include "cmaps/mesh/mesh_io.h"
#include "cmaps/mesh/triangle_mesh.h"

namespace cmaps::mesh_internal {

// One kind of record a file header declares: its count and the fewest bytes one record
// can take in the file (a lower bound for ascii, exact for fixed-size binary records).
struct DeclaredRecords {
  absl::string_view what;  // plural noun for messages: "vertices", "faces"
  int64_t count = 0;
  int64_t min_bytes = 0;
};

// InvalidArgument unless all the records fit in `available_bytes` together, e.g.
// "header declares 2147483648 vertices but the file can hold at most 12" (at most:
// with every other kind of record at its minimum size). Records with min_bytes 0 are
// not checked. Never overflows.
absl::Status CheckDeclaredCounts(absl::Span<const DeclaredRecords> records,
                                 int64_t available_bytes);

class MeshBuilder {
 public:
  explicit MeshBuilder(const MeshLoadOptions& options) : options_(options) {}

  // ResourceExhausted if header counts exceed the limits, e.g. "header declares
  // 30000000 vertices, more than max_vertices = 20000000".
  absl::Status CheckLimits(int64_t vertices, int64_t faces) const;
  // Reserves room. Call only with counts already checked by CheckDeclaredCounts and
  // CheckLimits, so nothing is allocated from an unchecked count.
  void Reserve(int64_t vertices, int64_t faces);

  // Vertex number num_vertices(). InvalidArgument on a NaN or Inf coordinate,
  // ResourceExhausted beyond max_vertices.
  absl::Status AddVertex(double x, double y, double z);
  // One face of the file (0-based vertex ids); fan-triangulated if it has more than 3
  // vertices. InvalidArgument if it has fewer than 3 or a negative or huge id,
  // ResourceExhausted beyond max_faces triangles. Ids beyond the vertex count are
  // caught by Finish (a PLY face element may come before the vertex element).
  absl::Status AddFace(absl::Span<const int64_t> ids);
  // Checks every face id against the final vertex count.
  absl::Status Finish() const;

  int64_t num_vertices() const { return static_cast<int64_t>(xyz_.size() / 3); }
  int64_t num_input_faces() const { return input_faces_; }
  int64_t polygons_triangulated() const { return polygons_triangulated_; }

  // What the reader found, for MeshReport.
  void set_format(std::string format) { format_ = std::move(format); }
  const std::string& format() const { return format_; }
  void set_merged_corners(int64_t merged) { merged_corners_ = merged; }
  int64_t merged_corners() const { return merged_corners_; }

  // Moves the arrays into a TriangleMesh (call once, after Finish succeeded).
  TriangleMesh TakeMesh(std::string name);

 private:
  const MeshLoadOptions options_;
  std::vector<double> xyz_;     // 3 per vertex
  std::vector<int> triangles_;  // 3 per triangle
  int64_t input_faces_ = 0;
  int64_t polygons_triangulated_ = 0;
  int64_t max_id_ = -1;  // largest id seen, and the face that used it
  int64_t max_id_face_ = -1;
  std::string format_;
  int64_t merged_corners_ = 0;
};

}  // namespace cmaps::mesh_internal

#endif  // CMAPS_MESH_INTERNAL_MESH_BUILDER_H_
