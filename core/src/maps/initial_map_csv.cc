// Reading and writing initial maps as CSV (format and error rules in initial_map_csv.h).
#include "cmaps/maps/initial_map_csv.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <fstream>
#include <istream>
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
#include "cmaps/base/status_macros.h"
#include "maps/internal/sample_votes.h"
#include "maps/internal/snap_distance.h"

namespace cmaps {
namespace {

constexpr absl::string_view kColumns[] = {"source_shape", "target_shape", "source_vertex",
                                          "target_vertex", "weight"};

absl::string_view Trim(absl::string_view field) {
  while (!field.empty() && (field.front() == ' ' || field.front() == '\t')) {
    field.remove_prefix(1);
  }
  while (!field.empty() && (field.back() == ' ' || field.back() == '\t')) {
    field.remove_suffix(1);
  }
  return field;
}

// Shortens a field quoted in an error message, so a garbled line cannot make the
// message huge.
std::string Quote(absl::string_view field) {
  constexpr size_t kMax = 40;
  if (field.size() <= kMax) return absl::StrCat("'", field, "'");
  return absl::StrCat("'", field.substr(0, kMax), "...'");
}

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
    if (!absl::EqualsIgnoreCase(Trim(fields[c]), kColumns[c])) {
      return LineError(line_number,
                       absl::StrCat("garbled header: column ", c + 1, " is ",
                                    Quote(Trim(fields[c])), ", expected '", kColumns[c],
                                    "' (header: '", expected, "', weight optional)"));
    }
  }
  return static_cast<int>(fields.size());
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
  absl::flat_hash_map<std::string, int> shape_index;
  for (size_t i = 0; i < shapes.size(); ++i) {
    if (!shape_index.emplace(shapes[i].name, static_cast<int>(i)).second) {
      return absl::InvalidArgumentError(
          absl::StrCat("two shapes of the collection are named ", Quote(shapes[i].name)));
    }
  }

  InitialMapCsvSummary local;
  std::vector<char> buffer(static_cast<size_t>(options.max_line_length) + 2);
  int columns = 0;  // 0 until the header is read
  std::vector<PairVotes> pairs;
  absl::flat_hash_map<int64_t, int> pair_index;  // source * n + target -> into pairs
  int last_pair = -1;
  int64_t rows = 0;
  int64_t line_number = 0;
  std::vector<absl::string_view> fields;
  while (true) {
    in.getline(buffer.data(), static_cast<std::streamsize>(buffer.size()));
    const std::streamsize extracted = in.gcount();
    if (in.bad()) return absl::DataLossError("read error");
    if (in.fail()) {
      if (in.eof() && extracted == 0) break;  // end of input
      return LineError(
          line_number + 1,
          absl::StrCat("longer than ", options.max_line_length, " characters"));
    }
    ++line_number;
    // gcount counts the extracted line break too, unless the input ended first.
    const bool ended = in.eof();
    absl::string_view line(buffer.data(),
                           static_cast<size_t>(ended ? extracted : extracted - 1));
    if (absl::EndsWith(line, "\r")) line.remove_suffix(1);
    if (static_cast<int64_t>(line.size()) > options.max_line_length) {
      return LineError(line_number, absl::StrCat("longer than ", options.max_line_length,
                                                 " characters"));
    }
    if (Trim(line).empty()) {
      if (ended) break;
      continue;
    }
    if (columns == 0) {
      absl::StatusOr<int> header = ParseHeader(line, line_number);
      if (!header.ok()) return header.status();
      columns = *header;
      local.has_weight_column = columns == 5;
      if (ended) break;
      continue;
    }

    fields = absl::StrSplit(line, ',');
    if (static_cast<int>(fields.size()) != columns) {
      return LineError(line_number, absl::StrCat("expected ", columns, " columns, got ",
                                                 fields.size()));
    }
    if (++rows > options.max_rows) {
      return LineError(line_number,
                       absl::StrCat("more than max_rows = ", options.max_rows, " rows"));
    }
    int ids[2];
    for (int c = 0; c < 2; ++c) {
      const absl::string_view name = Trim(fields[c]);
      auto it = shape_index.find(name);
      if (it == shape_index.end()) {
        return LineError(line_number,
                         absl::StrCat("unknown ", c == 0 ? "source" : "target", " shape ",
                                      Quote(name)));
      }
      ids[c] = it->second;
    }
    if (ids[0] == ids[1]) {
      return LineError(line_number, absl::StrCat("source and target are the same shape ",
                                                 Quote(Trim(fields[0]))));
    }
    int vertices[2];
    for (int c = 0; c < 2; ++c) {
      const absl::string_view field = Trim(fields[2 + c]);
      const char* what = c == 0 ? "source_vertex" : "target_vertex";
      if (!absl::SimpleAtoi(field, &vertices[c])) {
        return LineError(line_number,
                         absl::StrCat(what, " ", Quote(field), " is not an integer"));
      }
      const Shape& shape = shapes[ids[c]];
      const int num_vertices = static_cast<int>(shape.vertex_to_sample.size());
      if (vertices[c] < 0 || vertices[c] >= num_vertices) {
        return LineError(line_number,
                         absl::StrCat(what, " ", vertices[c], " outside [0, ",
                                      num_vertices, ") of shape ", Quote(shape.name)));
      }
    }
    double weight = 1.0;
    if (columns == 5) {
      const absl::string_view field = Trim(fields[4]);
      if (!field.empty()) {  // an empty weight field means the default, 1
        if (!absl::SimpleAtod(field, &weight)) {
          return LineError(line_number,
                           absl::StrCat("weight ", Quote(field), " is not a number"));
        }
        if (!std::isfinite(weight) || !(weight > 0.0)) {
          return LineError(line_number, absl::StrCat("weight ", Quote(field),
                                                     " must be positive and finite"));
        }
      }
    }

    const int64_t key =
        static_cast<int64_t>(ids[0]) * static_cast<int64_t>(shapes.size()) + ids[1];
    if (last_pair < 0 || pairs[last_pair].source != ids[0] ||
        pairs[last_pair].target != ids[1]) {
      auto [it, inserted] = pair_index.emplace(key, static_cast<int>(pairs.size()));
      if (inserted) pairs.emplace_back(ids[0], ids[1], shapes[ids[0]].num_samples());
      last_pair = it->second;
    }
    PairVotes& pair = pairs[last_pair];
    pair.weight_sum += weight;
    ++pair.rows;
    ++local.snap.rows;
    const Shape& source = shapes[ids[0]];
    const Shape& target = shapes[ids[1]];
    const int s = source.vertex_to_sample[vertices[0]];
    const int t = target.vertex_to_sample[vertices[1]];
    if (s < 0 || s >= source.num_samples() || t < 0 || t >= target.num_samples()) {
      ++local.snap.skipped_rows;
    } else {
      pair.votes.Add(s, t, internal::DistanceToSample(source, vertices[0], s),
                     line_number);
    }
    if (ended) break;
  }
  local.lines = line_number;
  if (columns == 0) {
    return absl::InvalidArgumentError(absl::StrCat("empty file: expected the header '",
                                                   kInitialMapCsvHeader,
                                                   "' (weight optional)"));
  }

  std::sort(pairs.begin(), pairs.end(), [](const PairVotes& a, const PairVotes& b) {
    return std::pair(a.source, a.target) < std::pair(b.source, b.target);
  });
  std::vector<InitialMap> maps;
  maps.reserve(pairs.size());
  for (const PairVotes& pair : pairs) {
    InitialMap map;
    map.source = pair.source;
    map.target = pair.target;
    map.weight = pair.weight_sum / static_cast<double>(pair.rows);
    int64_t mapped = 0;
    map.map = pair.votes.Resolve(&local.snap.outvoted_rows, &mapped);
    local.snap.mapped_samples += mapped;
    if (mapped == 0) {
      // Every row of this pair was on a vertex without a sample: no information.
      ++local.dropped_maps;
      continue;
    }
    maps.push_back(std::move(map));
  }
  local.maps = static_cast<int>(maps.size());
  if (summary != nullptr) *summary = local;
  return maps;
}

absl::StatusOr<std::vector<InitialMap>> ReadInitialMapsCsv(
    const std::filesystem::path& path, std::span<const Shape> shapes,
    const InitialMapCsvOptions& options, InitialMapCsvSummary* summary) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return OpenError(path);
  absl::StatusOr<std::vector<InitialMap>> maps =
      ParseInitialMapsCsv(in, shapes, options, summary);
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
  std::ifstream in(path, std::ios::binary);
  if (!in) return OpenError(path);
  return ParseModelGraphCsv(in, path.string(), shapes, options, summary);
}

absl::Status WriteInitialMapsCsv(std::span<const VertexMap> maps,
                                 std::span<const std::string> shape_names,
                                 std::ostream& out) {
  for (const std::string& name : shape_names) {
    if (name.empty() || name.find_first_of(",\r\n") != std::string::npos ||
        Trim(name) != name) {
      return absl::InvalidArgumentError(
          absl::StrCat("shape name ", Quote(name), " cannot be written to CSV"));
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
    if (!(map.weight > 0.0) || !std::isfinite(map.weight)) {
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
      std::error_code ignored;
      std::filesystem::remove(temporary, ignored);
      return absl::Status(status.code(),
                          absl::StrCat(path.string(), ": ", status.message()));
    }
  }
  return CommitTemporaryFile(temporary, path);
}

}  // namespace cmaps
