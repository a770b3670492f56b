// PLY vertex colours, read by core's PLY parser (cmaps/mesh/ply_properties.h) so that
// `cmaps transfer` accepts exactly the PLY files cmaps loads as meshes; here only the
// choice of the colour properties and their scaling to [0, 1].
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "cmaps/mesh/ply_properties.h"
#include "transfer/attribute_readers.h"

namespace cmaps::cli {
namespace {

// The names a colour channel goes by (0 red, 1 green, 2 blue), as PLY writers use them.
bool IsChannel(const PlyProperty& property, int channel) {
  static constexpr absl::string_view kNames[3][3] = {{"red", "r", "diffuse_red"},
                                                     {"green", "g", "diffuse_green"},
                                                     {"blue", "b", "diffuse_blue"}};
  if (property.is_list) return false;
  return std::find(std::begin(kNames[channel]), std::end(kNames[channel]),
                   property.name) != std::end(kNames[channel]);
}

// The red, green and blue properties' names: exactly one property for each channel.
absl::StatusOr<std::vector<std::string>> ColorNames(
    const std::vector<PlyProperty>& properties, const std::string& file) {
  std::vector<std::string> names(3);
  for (int c = 0; c < 3; ++c) {
    for (const PlyProperty& property : properties) {
      if (!IsChannel(property, c)) continue;
      if (!names[c].empty()) {
        return absl::InvalidArgumentError(
            absl::StrCat(file, ": its vertices have two properties of one colour (",
                         names[c], " and ", property.name, ")"));
      }
      names[c] = property.name;
    }
    if (names[c].empty()) {
      return absl::InvalidArgumentError(
          absl::StrCat(file, ": its vertices have no red, green and blue properties"));
    }
  }
  return names;
}

// One colour component in [0, 1] from a value of `type`.
double ColorComponent(PlyScalarType type, double value) {
  if (type == PlyScalarType::kUint8 || type == PlyScalarType::kInt8) value /= 255.0;
  if (type == PlyScalarType::kUint16 || type == PlyScalarType::kInt16) value /= 65535.0;
  if (!std::isfinite(value)) return 0.0;
  return std::clamp(value, 0.0, 1.0);
}

}  // namespace

absl::StatusOr<AttributeChannel> ReadPlyColors(const std::filesystem::path& path,
                                               absl::string_view bytes) {
  const std::string file = path.filename().string();
  const std::string_view data(bytes.data(), bytes.size());
  absl::StatusOr<std::vector<PlyProperty>> properties =
      ListPlyVertexProperties(data, file);
  if (!properties.ok()) return properties.status();
  absl::StatusOr<std::vector<std::string>> names = ColorNames(*properties, file);
  if (!names.ok()) return names.status();
  absl::StatusOr<PlyVertexValues> read = ReadPlyVertexProperties(data, file, *names);
  if (!read.ok()) return read.status();
  AttributeChannel channel{
      "color", AttributeKind::kColor, 3, std::move(read->values), {}};
  for (size_t i = 0; i < channel.values.size(); ++i) {
    channel.values[i] = ColorComponent(read->types[i % 3], channel.values[i]);
  }
  return channel;
}

}  // namespace cmaps::cli
