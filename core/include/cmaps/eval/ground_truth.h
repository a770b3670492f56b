// Ground-truth correspondences through a template, the convention of the FAUST /
// TOSCA benchmark files (../shared/data/README.md) and of the default collection:
// template point k corresponds to vertex template_to_vertex[k] of every shape, so
// A(template_to_vertex_A[k]) <-> B(template_to_vertex_B[k]).
#ifndef CMAPS_EVAL_GROUND_TRUTH_H_
#define CMAPS_EVAL_GROUND_TRUTH_H_

#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"

namespace cmaps {

struct ShapeGroundTruth {
  std::vector<int> template_to_vertex;  // 0-based vertex ids
  std::optional<std::vector<int>>
      template_to_vertex_mirrored;  // left-right flip:
                                    // entry k is the vertex of this shape at the MIRROR
                                    // image of template point k, so
                                    // A(template_to_vertex_A[k]) <-> B(mirrored_B[k]) is
                                    // the flipped ground truth.

  int num_template_points() const { return static_cast<int>(template_to_vertex.size()); }
};

// Reads a `.vts` file: one 1-based vertex id per line, returned 0-based. Leading and
// trailing blanks (and a '\r' of CRLF files) on a line are ignored, and so are blank
// lines at the very end of the file. Fails (InvalidArgument) naming the file and the
// 1-based line on a non-integer, more than one value on a line, an id < 1, an id >
// num_vertices, or a blank line between entries (line k is template point k, so a gap
// would silently shift every later entry). An empty file is InvalidArgument, a
// missing one NotFound; files over 64 MiB are refused (ResourceExhausted).
absl::StatusOr<std::vector<int>> ReadVts(const std::filesystem::path& path,
                                         int num_vertices);

// Writes 0-based `vertex_ids` as a 1-based `.vts` file (one id per line), through a
// temporary file and a rename. Fails (InvalidArgument) on a negative id.
absl::Status WriteVts(std::span<const int> vertex_ids, const std::filesystem::path& path);

// Reads corres/<name>.vts and, when present, corres/<name>.sym.vts of a benchmark
// folder (faust5k, tosca5k, and the default collection written by cmaps). Both files
// must list the same number of template points.
absl::StatusOr<ShapeGroundTruth> ReadTemplateGroundTruth(
    const std::filesystem::path& collection_dir, const std::string& shape_name,
    int num_vertices);

// faust10: identical connectivity, so the template is the vertex list itself
// (template_to_vertex[k] = k). No mirror map: faust_registrations.sym.labels gives
// only the side (-1 / 1) of every vertex, not which vertex is the mirror of which;
// it is read by ReadSideLabels and used as a flip rate (cmaps/eval/side_labels.h).
ShapeGroundTruth IdentityGroundTruth(int num_vertices);

}  // namespace cmaps

#endif  // CMAPS_EVAL_GROUND_TRUTH_H_
