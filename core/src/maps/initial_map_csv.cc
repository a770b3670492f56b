// Reading and writing initial maps as CSV (format and error rules in initial_map_csv.h).
#include "cmaps/maps/initial_map_csv.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <fstream>
#include <istream>
#include <optional>
#include <ostream>
#include <system_error>
#include <utility>

#include "absl/container/flat_hash_map.h"
#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_split.h"
#include "absl/strings/string_view.h"
#include "cmaps/base/atomic_file.h"
#include "cmaps/base/file_error.h"
#include "cmaps/base/input_file.h"
#include "cmaps/base/line_reader.h"
#include "cmaps/base/message_quote.h"
#include "cmaps/base/shape_name.h"
#include "cmaps/base/status_macros.h"
#include "maps/internal/sample_votes.h"
#include "maps/internal/snap_distance.h"

namespace cmaps {
namespace {

constexpr absl::string_view kColumns[] = {"source_shape", "target_shape", "source_vertex",
                                          "target_vertex", "weight"};

std::string Quote(absl::string_view field) { return QuoteInMessage(field); }

absl::Status LineError(int64_t line, absl::string_view reason) {
  return absl::InvalidArgumentError(absl::StrCat("line ", line, ": ", reason));
}

// Returns the number of columns (4 or 5) of a valid header.
absl::StatusOr<int> ParseHeader(absl::string_view line, int64_t line_number) {
  // A UTF-8 byte order mark, as some spreadsheet programs write it.
  if (absl::StartsWith(line, "\xEF\xBB\xBF")) line.remove_prefix(3);
  const std::vector<absl::string_view> fields = absl::StrSplit(line, ',');
  const std::string expected = kInitialMapCsvHeader;
  if (fields.size() != 4 && fields.size() != 5) {
    return LineError(line_number, absl::StrCat("expected the header '", expected,
                                               "' (weight optional), got ", fields.size(),
                                               " columns"));
  }
  for (size_t c = 0; c < fields.size(); ++c) {
    if (!absl::EqualsIgnoreCase(TrimBlanks(fields[c]), kColumns[c])) {
      return LineError(
          line_number,
          absl::StrCat("garbled header: column ", c + 1, " is ",
                       Quote(TrimBlanks(fields[c])), ", expected '", kColumns[c],
                       "' (header: '", expected, "', weight optional)"));
    }
  }
  return static_cast<int>(fields.size());
}

// One data row, checked against the collection.
struct Row {
  int shapes[2];    // source, target: indices into the collection
  int vertices[2];  // source_vertex, target_vertex: ids of their meshes
  double weight = 1.0;
};

using ShapeIndex = absl::flat_hash_map<std::string, int>;

absl::StatusOr<ShapeIndex> IndexShapes(std::span<const Shape> shapes) {
  ShapeIndex index;
  for (size_t i = 0; i < shapes.size(); ++i) {
    if (!index.emplace(shapes[i].name, static_cast<int>(i)).second) {
      return absl::InvalidArgumentError(
          absl::StrCat("two shapes of the collection are named ", Quote(shapes[i].name)));
    }
  }
  return index;
}

absl::Status ParseShapes(std::span<const absl::string_view> fields,
                         const ShapeIndex& index, int64_t line, Row& row) {
  for (int c = 0; c < 2; ++c) {
    const absl::string_view name = TrimBlanks(fields[c]);
    auto it = index.find(name);
    if (it == index.end()) {
      return LineError(line, absl::StrCat("unknown ", c == 0 ? "source" : "target",
                                          " shape ", Quote(name)));
    }
    row.shapes[c] = it->second;
  }
  if (row.shapes[0] == row.shapes[1]) {
    return LineError(line, absl::StrCat("source and target are the same shape ",
                                        Quote(TrimBlanks(fields[0]))));
  }
  return absl::OkStatus();
}

absl::Status ParseVertices(std::span<const absl::string_view> fields,
                           std::span<const Shape> shapes, int64_t line, Row& row) {
  for (int c = 0; c < 2; ++c) {
    const absl::string_view field = TrimBlanks(fields[2 + c]);
    const char* what = c == 0 ? "source_vertex" : "target_vertex";
    if (!absl::SimpleAtoi(field, &row.vertices[c])) {
      return LineError(line, absl::StrCat(what, " ", Quote(field), " is not an integer"));
    }
    const Shape& shape = shapes[row.shapes[c]];
    const int num_vertices = static_cast<int>(shape.vertex_to_sample.size());
    if (row.vertices[c] < 0 || row.vertices[c] >= num_vertices) {
      return LineError(
          line, absl::StrCat(what, " ", row.vertices[c], " outside [0, ", num_vertices,
                             ") of shape ", Quote(shape.name)));
    }
  }
  return absl::OkStatus();
}

// An empty weight field means the default, 1.
absl::Status ParseWeight(absl::string_view field, int64_t line, Row& row) {
  field = TrimBlanks(field);
  if (field.empty()) return absl::OkStatus();
  if (!absl::SimpleAtod(field, &row.weight)) {
    return LineError(line, absl::StrCat("weight ", Quote(field), " is not a number"));
  }
  if (!(row.weight >= kMinInitialMapWeight && row.weight <= kMaxInitialMapWeight)) {
    return LineError(line, absl::StrFormat("weight %s outside [%g, %g]", Quote(field),
                                           kMinInitialMapWeight, kMaxInitialMapWeight));
  }
  return absl::OkStatus();
}

absl::StatusOr<Row> ParseRow(absl::string_view line, int columns, const ShapeIndex& index,
                             std::span<const Shape> shapes, int64_t line_number) {
  const std::vector<absl::string_view> fields = absl::StrSplit(line, ',');
  if (static_cast<int>(fields.size()) != columns) {
    return LineError(line_number,
                     absl::StrCat("expected ", columns, " columns, got ", fields.size()));
  }
  Row row;
  CMAPS_RETURN_IF_ERROR(ParseShapes(fields, index, line_number, row));
  CMAPS_RETURN_IF_ERROR(ParseVertices(fields, shapes, line_number, row));
  if (columns == 5) CMAPS_RETURN_IF_ERROR(ParseWeight(fields[4], line_number, row));
  return row;
}

struct PairVotes {
  explicit PairVotes(int source, int target, int num_source_samples)
      : source(source), target(target), votes(num_source_samples) {}
  int source;
  int target;
  internal::SampleVotes votes;
  double weight_sum = 0.0;
  int64_t rows = 0;
};

// The rows' votes, per (source, target) pair in order of first appearance. Rows of one
// pair usually come together, so the last pair is tried before the hash map.
class PairTable {
 public:
  explicit PairTable(std::span<const Shape> shapes) : shapes_(shapes) {}

  void Add(const Row& row, int64_t line, SnapSummary& snap) {
    PairVotes& pair = PairOf(row.shapes[0], row.shapes[1]);
    pair.weight_sum += row.weight;
    ++pair.rows;
    ++snap.rows;
    const Shape& source = shapes_[row.shapes[0]];
    const Shape& target = shapes_[row.shapes[1]];
    const int s = source.vertex_to_sample[row.vertices[0]];
    const int t = target.vertex_to_sample[row.vertices[1]];
    if (s < 0 || s >= source.num_samples() || t < 0 || t >= target.num_samples()) {
      ++snap.skipped_rows;
      return;
    }
    pair.votes.Add(s, t, internal::DistanceToSample(source, row.vertices[0], s), line);
  }

  // One map per pair with a mapped sample, sorted by (source, target); pairs without
  // one are counted in dropped_maps.
  std::vector<InitialMap> Resolve(InitialMapCsvSummary& summary) {
    std::sort(pairs_.begin(), pairs_.end(), [](const PairVotes& a, const PairVotes& b) {
      return std::pair(a.source, a.target) < std::pair(b.source, b.target);
    });
    std::vector<InitialMap> maps;
    maps.reserve(pairs_.size());
    for (const PairVotes& pair : pairs_) {
      InitialMap map;
      map.source = pair.source;
      map.target = pair.target;
      map.weight = pair.weight_sum / static_cast<double>(pair.rows);
      int64_t mapped = 0;
      map.map = pair.votes.Resolve(&summary.snap.outvoted_rows, &mapped);
      summary.snap.mapped_samples += mapped;
      if (mapped == 0) {
        // Every row of this pair was on a vertex without a sample: no information.
        ++summary.dropped_maps;
        continue;
      }
      maps.push_back(std::move(map));
    }
    return maps;
  }

 private:
  PairVotes& PairOf(int source, int target) {
    if (last_ >= 0 && pairs_[last_].source == source && pairs_[last_].target == target) {
      return pairs_[last_];
    }
    const int64_t key =
        static_cast<int64_t>(source) * static_cast<int64_t>(shapes_.size()) + target;
    auto [it, inserted] = index_.emplace(key, static_cast<int>(pairs_.size()));
    if (inserted) pairs_.emplace_back(source, target, shapes_[source].num_samples());
    last_ = it->second;
    return pairs_[last_];
  }

  std::span<const Shape> shapes_;
  std::vector<PairVotes> pairs_;
  absl::flat_hash_map<int64_t, int> index_;  // source * n + target -> into pairs_
  int last_ = -1;
};

}  // namespace

absl::Status InitialMapCsvOptions::Validate() const {
  if (max_line_length < 16 || max_line_length > (1 << 24)) {
    return absl::InvalidArgumentError(
        absl::StrCat("max_line_length must be in [16, 2^24], got ", max_line_length));
  }
  if (max_rows < 0) {
    return absl::InvalidArgumentError(
        absl::StrCat("max_rows must be >= 0, got ", max_rows));
  }
  return absl::OkStatus();
}

absl::StatusOr<std::vector<InitialMap>> ParseInitialMapsCsv(
    std::istream& in, std::span<const Shape> shapes, const InitialMapCsvOptions& options,
    InitialMapCsvSummary* summary) {
  CMAPS_RETURN_IF_ERROR(options.Validate());
  CMAPS_ASSIGN_OR_RETURN(const ShapeIndex index, IndexShapes(shapes));
  InitialMapCsvSummary local;
  LineReader lines(in, options.max_line_length);
  PairTable pairs(shapes);
  int columns = 0;  // 0 until the header is read
  int64_t rows = 0;
  while (true) {
    absl::StatusOr<std::optional<absl::string_view>> next = lines.Next();
    if (absl::IsInvalidArgument(next.status())) {
      return LineError(lines.number(), next.status().message());
    }
    CMAPS_ASSIGN_OR_RETURN(const std::optional<absl::string_view> line, std::move(next));
    if (!line) break;
    if (TrimBlanks(*line).empty()) continue;
    if (columns == 0) {
      CMAPS_ASSIGN_OR_RETURN(columns, ParseHeader(*line, lines.number()));
      local.has_weight_column = columns == 5;
      continue;
    }
    if (++rows > options.max_rows) {
      return LineError(lines.number(),
                       absl::StrCat("more than max_rows = ", options.max_rows, " rows"));
    }
    CMAPS_ASSIGN_OR_RETURN(const Row row,
                           ParseRow(*line, columns, index, shapes, lines.number()));
    pairs.Add(row, lines.number(), local.snap);
  }
  local.lines = lines.number();
  if (columns == 0) {
    return absl::InvalidArgumentError(absl::StrCat("empty file: expected the header '",
                                                   kInitialMapCsvHeader,
                                                   "' (weight optional)"));
  }
  std::vector<InitialMap> maps = pairs.Resolve(local);
  local.maps = static_cast<int>(maps.size());
  if (summary != nullptr) *summary = local;
  return maps;
}

absl::StatusOr<std::vector<InitialMap>> ReadInitialMapsCsv(
    const std::filesystem::path& path, std::span<const Shape> shapes,
    const InitialMapCsvOptions& options, InitialMapCsvSummary* summary) {
  CMAPS_ASSIGN_OR_RETURN(const InputFile file, InputFile::Open(path));
  absl::StatusOr<std::vector<InitialMap>> maps =
      ParseInitialMapsCsv(*file.Stream(), shapes, options, summary);
  if (!maps.ok()) {
    return absl::Status(maps.status().code(),
                        absl::StrCat(path.string(), ": ", maps.status().message()));
  }
  return maps;
}

absl::StatusOr<ModelGraph> ParseModelGraphCsv(std::istream& in, const std::string& name,
                                              std::span<const Shape> shapes,
                                              const InitialMapCsvOptions& options,
                                              InitialMapCsvSummary* summary) {
  absl::StatusOr<std::vector<InitialMap>> maps =
      ParseInitialMapsCsv(in, shapes, options, summary);
  if (!maps.ok()) {
    return absl::Status(maps.status().code(),
                        absl::StrCat(name, ": ", maps.status().message()));
  }
  std::vector<int> samples_per_shape;
  samples_per_shape.reserve(shapes.size());
  for (const Shape& shape : shapes) samples_per_shape.push_back(shape.num_samples());
  ModelGraph graph(static_cast<int>(shapes.size()));
  for (InitialMap& map : *maps) {
    if (absl::Status status = graph.AddMap(std::move(map), samples_per_shape);
        !status.ok()) {
      return absl::Status(status.code(), absl::StrCat(name, ": ", status.message()));
    }
  }
  return graph;
}

absl::StatusOr<ModelGraph> ReadModelGraphCsv(const std::filesystem::path& path,
                                             std::span<const Shape> shapes,
                                             const InitialMapCsvOptions& options,
                                             InitialMapCsvSummary* summary) {
  CMAPS_ASSIGN_OR_RETURN(const InputFile file, InputFile::Open(path));
  return ParseModelGraphCsv(*file.Stream(), path.string(), shapes, options, summary);
}

absl::Status WriteInitialMapsCsv(std::span<const VertexMap> maps,
                                 std::span<const std::string> shape_names,
                                 std::ostream& out) {
  for (const std::string& name : shape_names) {
    if (absl::Status valid = CheckShapeName(name); !valid.ok()) {
      return absl::InvalidArgumentError(
          absl::StrCat("cannot write to CSV: ", valid.message()));
    }
  }
  const int n = static_cast<int>(shape_names.size());
  for (const VertexMap& map : maps) {
    if (map.source < 0 || map.source >= n || map.target < 0 || map.target >= n ||
        map.source == map.target) {
      return absl::InvalidArgumentError(
          absl::StrCat("vertex map ", map.source, " -> ", map.target,
                       ": bad shape indices for ", n, " shapes"));
    }
    if (map.source_vertices.size() != map.target_vertices.size()) {
      return absl::InvalidArgumentError(
          absl::StrCat("vertex map ", map.source, " -> ", map.target,
                       ": vertex lists of different lengths"));
    }
    if (!(map.weight >= kMinInitialMapWeight && map.weight <= kMaxInitialMapWeight)) {
      return absl::InvalidArgumentError(absl::StrCat(
          "vertex map ", map.source, " -> ", map.target, ": weight ", map.weight));
    }
    for (size_t r = 0; r < map.source_vertices.size(); ++r) {
      if (map.source_vertices[r] < 0 || map.target_vertices[r] < 0) {
        return absl::InvalidArgumentError(absl::StrCat(
            "vertex map ", map.source, " -> ", map.target, ": negative vertex id"));
      }
    }
  }
  out << kInitialMapCsvHeader << '\n';
  std::string chunk;
  for (const VertexMap& map : maps) {
    const std::string prefix =
        absl::StrCat(shape_names[map.source], ",", shape_names[map.target], ",");
    const std::string weight = absl::StrFormat("%.17g", map.weight);
    for (size_t r = 0; r < map.source_vertices.size(); ++r) {
      absl::StrAppend(&chunk, prefix, map.source_vertices[r], ",", map.target_vertices[r],
                      ",", weight, "\n");
      if (chunk.size() > (1 << 16)) {
        out << chunk;
        chunk.clear();
      }
    }
  }
  out << chunk;
  out.flush();
  if (!out) return absl::DataLossError("write error");
  return absl::OkStatus();
}

absl::Status WriteInitialMapsCsv(std::span<const VertexMap> maps,
                                 std::span<const std::string> shape_names,
                                 const std::filesystem::path& path) {
  const std::filesystem::path temporary = TemporaryPathFor(path);
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (!out) return FileError("open for writing", temporary.string(), errno);
    absl::Status status = WriteInitialMapsCsv(maps, shape_names, out);
    out.close();
    if (status.ok() && !out) status = absl::DataLossError("write error on close");
    if (!status.ok()) {
      DiscardTemporaryFile(temporary);
      return absl::Status(status.code(),
                          absl::StrCat(path.string(), ": ", status.message()));
    }
  }
  return CommitTemporaryFile(temporary, path);
}

}  // namespace cmaps
