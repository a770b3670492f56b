// The user's initial maps as CSV, and the writer for the same format.
//
// Format: a header line, then one correspondence per line:
//   source_shape,target_shape,source_vertex,target_vertex[,weight]
// Shape names are the shapes' names (file stems) in the collection; the writer refuses
// names that break base/shape_name.h. Vertex ids are
// 0-based ids of the input meshes. The optional weight (default 1) must lie in
// [kMinInitialMapWeight, kMaxInitialMapWeight] (so that the products of weights along
// the walks of the diffusion, at most max_steps = 20 factors, stay far from overflow
// and underflow); the weight w_ij^init of a map is the mean of the weights of all its
// rows. Rows of
// one (source, target) pair need not be contiguous. Fields are trimmed of spaces and
// tabs; no quoting (shape names must not contain commas); blank lines are skipped;
// "\r\n" line ends are accepted. Rows are snapped to samples with the rule of
// vertex_map.h (majority vote per source sample; ties to the row whose source vertex
// is nearest to the sample, then to the first row). Source samples without a row stay
// kUnmapped.
//
// Errors (InvalidArgument, naming the 1-based line and the reason): empty file,
// missing or garbled header, wrong column count, unknown shape, source == target,
// non-integer or out-of-range vertex, a weight that is no number or lies outside the
// range, a line longer than max_line_length, more than max_rows rows. Quoted fields
// are cut to a few dozen characters with control bytes escaped
// (base/message_quote.h). The file is streamed:
// memory is bounded by the distinct (map, source sample, target sample) votes, never by
// the file's size.
#ifndef CMAPS_MAPS_INITIAL_MAP_CSV_H_
#define CMAPS_MAPS_INITIAL_MAP_CSV_H_

#include <cstdint>
#include <filesystem>
#include <iosfwd>
#include <span>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "cmaps/maps/model_graph.h"
#include "cmaps/maps/vertex_map.h"
#include "cmaps/shape/shape.h"

namespace cmaps {

inline constexpr char kInitialMapCsvHeader[] =
    "source_shape,target_shape,source_vertex,target_vertex,weight";
inline constexpr double kMinInitialMapWeight = 1e-6;
inline constexpr double kMaxInitialMapWeight = 1e6;

struct InitialMapCsvOptions {
  int max_line_length = 4096;      // characters per line, line end excluded
  int64_t max_rows = 200'000'000;  // data rows; a larger file is refused
  absl::Status Validate() const;
};

struct InitialMapCsvSummary {
  int64_t lines = 0;  // lines read, header and blank lines included
  bool has_weight_column = false;
  int maps = 0;          // maps returned: distinct (source, target) pairs
  int dropped_maps = 0;  // pairs all of whose rows were skipped (no sample)
  SnapSummary snap;      // rows, skipped, outvoted, mapped samples (all maps)
};

// Reads initial maps between `shapes` (indices = positions in the span) from `in`.
// The result is sorted by (source, target), with sample ids in the maps.
absl::StatusOr<std::vector<InitialMap>> ParseInitialMapsCsv(
    std::istream& in, std::span<const Shape> shapes,
    const InitialMapCsvOptions& options = {}, InitialMapCsvSummary* summary = nullptr);

// As above from a file; NotFound when it does not exist (base/file_error.h). Error
// messages start with the path.
absl::StatusOr<std::vector<InitialMap>> ReadInitialMapsCsv(
    const std::filesystem::path& path, std::span<const Shape> shapes,
    const InitialMapCsvOptions& options = {}, InitialMapCsvSummary* summary = nullptr);

// ReadInitialMapsCsv, then every map added to a ModelGraph over `shapes`.
absl::StatusOr<ModelGraph> ReadModelGraphCsv(const std::filesystem::path& path,
                                             std::span<const Shape> shapes,
                                             const InitialMapCsvOptions& options = {},
                                             InitialMapCsvSummary* summary = nullptr);

// ParseInitialMapsCsv, then every map added to a ModelGraph over `shapes`; errors are
// prefixed with `name` (a path, or what the bytes came as).
absl::StatusOr<ModelGraph> ParseModelGraphCsv(std::istream& in, const std::string& name,
                                              std::span<const Shape> shapes,
                                              const InitialMapCsvOptions& options = {},
                                              InitialMapCsvSummary* summary = nullptr);

// Writes `maps` with the 5-column header; shape_names[i] names shape index i. Fails
// (InvalidArgument) on an out-of-range shape index, a name base/shape_name.h refuses,
// mismatched vertex lists, a negative vertex id or a weight the reader would refuse.
// Weights are written with 17 significant digits.
absl::Status WriteInitialMapsCsv(std::span<const VertexMap> maps,
                                 std::span<const std::string> shape_names,
                                 std::ostream& out);

// As above to a file, streamed to a temporary file that is fsynced and renamed onto
// `path` (base/atomic_file.h): a reader, or a crash, never sees half a file.
absl::Status WriteInitialMapsCsv(std::span<const VertexMap> maps,
                                 std::span<const std::string> shape_names,
                                 const std::filesystem::path& path);

}  // namespace cmaps

#endif  // CMAPS_MAPS_INITIAL_MAP_CSV_H_
