// A CSV of per-vertex values: "vertex,value[,value...]", one row per vertex.
#include <cmath>
#include <string>
#include <vector>

#include "absl/strings/ascii.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "transfer/attribute_readers.h"

namespace cmaps::cli {
namespace {

struct Table {
  std::vector<std::string> header;  // empty without a header line
  int columns = 0;                  // value columns (without "vertex")
  std::vector<int64_t> vertex;      // per row
  std::vector<double> values;       // row-major, `columns` per row
};

std::vector<absl::string_view> Fields(absl::string_view line) {
  std::vector<absl::string_view> fields = absl::StrSplit(line, ',');
  for (absl::string_view& field : fields) field = absl::StripAsciiWhitespace(field);
  return fields;
}

absl::StatusOr<Table> ParseTable(absl::string_view bytes, const std::string& file) {
  Table table;
  int number = 0;
  for (absl::string_view line : absl::StrSplit(bytes, '\n')) {
    ++number;
    line = absl::StripAsciiWhitespace(line);
    if (line.empty()) continue;
    const std::vector<absl::string_view> fields = Fields(line);
    int64_t vertex = 0;
    if (!absl::SimpleAtoi(fields[0], &vertex)) {
      if (table.vertex.empty() && table.header.empty()) {
        for (const absl::string_view f : fields) table.header.emplace_back(f);
        table.columns = static_cast<int>(fields.size()) - 1;
        continue;
      }
      return absl::InvalidArgumentError(
          absl::StrCat(file, ":", number, ": '", fields[0], "' is not a vertex id"));
    }
    const int columns = static_cast<int>(fields.size()) - 1;
    if (table.columns == 0) table.columns = columns;
    if (columns < 1 || columns != table.columns) {
      return absl::InvalidArgumentError(absl::StrCat(
          file, ":", number, ": ", columns, " values, expected ", table.columns));
    }
    table.vertex.push_back(vertex);
    for (int c = 1; c <= columns; ++c) {
      double value = 0;
      if (!absl::SimpleAtod(fields[c], &value) || !std::isfinite(value)) {
        return absl::InvalidArgumentError(
            absl::StrCat(file, ":", number, ": '", fields[c], "' is not a number"));
      }
      table.values.push_back(value);
    }
  }
  if (table.vertex.empty())
    return absl::InvalidArgumentError(absl::StrCat(file, ": no rows"));
  return table;
}

// The kind the header or the column count suggests.
AttributeKind GuessKind(const Table& table) {
  const auto header_is = [&](std::vector<absl::string_view> names) {
    if (table.header.size() != names.size() + 1) return false;
    for (size_t c = 0; c < names.size(); ++c) {
      if (absl::AsciiStrToLower(table.header[c + 1]) != names[c]) return false;
    }
    return true;
  };
  if (header_is({"red", "green", "blue"})) return AttributeKind::kColor;
  if (header_is({"u", "v"})) return AttributeKind::kUv;
  if (header_is({"label"})) return AttributeKind::kLabel;
  return table.columns == 1 ? AttributeKind::kScalar : AttributeKind::kVector;
}

std::string ChannelName(const Table& table, const std::filesystem::path& path) {
  if (table.header.size() == 2) return table.header[1];
  return path.stem().string();
}

}  // namespace

absl::StatusOr<AttributeChannel> ReadValuesCsv(const std::filesystem::path& path,
                                               absl::string_view bytes, int64_t vertices,
                                               std::optional<AttributeKind> kind) {
  const std::string file = path.filename().string();
  absl::StatusOr<Table> table = ParseTable(bytes, file);
  if (!table.ok()) return table.status();
  AttributeChannel channel;
  channel.kind = kind.value_or(GuessKind(*table));
  channel.name = ChannelName(*table, path);
  channel.components = table->columns;
  const bool labels = channel.kind == AttributeKind::kLabel;
  if (channel.kind != AttributeKind::kVector &&
      table->columns != DefaultComponents(channel.kind)) {
    return absl::InvalidArgumentError(absl::StrCat(
        file, ": ", table->columns, " value columns, but a ",
        AttributeKindName(channel.kind), " has ", DefaultComponents(channel.kind)));
  }
  std::vector<bool> seen(vertices, false);
  if (labels) {
    channel.labels.resize(vertices);
  } else {
    channel.values.resize(vertices * table->columns);
  }
  for (size_t r = 0; r < table->vertex.size(); ++r) {
    const int64_t v = table->vertex[r];
    if (v < 0 || v >= vertices) {
      return absl::InvalidArgumentError(
          absl::StrCat(file, ": vertex ", v, " is not a vertex of the source (0..",
                       vertices - 1, ")"));
    }
    if (seen[v]) {
      return absl::InvalidArgumentError(
          absl::StrCat(file, ": vertex ", v, " is listed twice"));
    }
    seen[v] = true;
    const double* row = &table->values[r * table->columns];
    if (labels) {
      if (row[0] != std::floor(row[0]) || std::abs(row[0]) > 9e15) {
        return absl::InvalidArgumentError(
            absl::StrCat(file, ": label of vertex ", v, " is not an integer"));
      }
      channel.labels[v] = static_cast<int64_t>(row[0]);
    } else {
      std::copy(row, row + table->columns, &channel.values[v * table->columns]);
    }
  }
  const int64_t listed = static_cast<int64_t>(table->vertex.size());
  if (listed != vertices) {
    return absl::InvalidArgumentError(absl::StrCat(
        file, ": values for ", listed, " of the ", vertices, " source vertices"));
  }
  return channel;
}

}  // namespace cmaps::cli
