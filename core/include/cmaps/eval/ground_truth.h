// Ground-truth correspondences through a template, the convention of the FAUST /
// TOSCA benchmark files (../shared/data/README.md) and of the default collection:
// template point k corresponds to vertex template_to_vertex[k] of every shape.
#ifndef CMAPS_EVAL_GROUND_TRUTH_H_
#define CMAPS_EVAL_GROUND_TRUTH_H_

#include <filesystem>
#include <optional>
#include <vector>

#include "absl/status/statusor.h"

namespace cmaps {

struct ShapeGroundTruth {
  std::vector<int> template_to_vertex;                 // 0-based vertex ids
  std::optional<std::vector<int>> template_to_vertex_mirrored;  // left-right flip
};

// Reads a `.vts` file: one 1-based vertex id per line. Fails naming the file and the
// line on a non-integer, an id < 1 or an id > num_vertices.
absl::StatusOr<std::vector<int>> ReadVts(const std::filesystem::path& path,
                                         int num_vertices);

// Reads corres/<name>.vts and, when present, corres/<name>.sym.vts of a benchmark
// folder (faust5k, tosca5k, and the default collection written by cmaps).
absl::StatusOr<ShapeGroundTruth> ReadTemplateGroundTruth(
    const std::filesystem::path& collection_dir, const std::string& shape_name,
    int num_vertices);

// faust10: identical connectivity, so the template is the vertex list itself. The
// mirror comes from `faust_registrations.sym.labels` when given (see eval docs).
ShapeGroundTruth IdentityGroundTruth(int num_vertices);

}  // namespace cmaps

#endif  // CMAPS_EVAL_GROUND_TRUTH_H_
