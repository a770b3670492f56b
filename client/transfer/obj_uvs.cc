// OBJ texture coordinates per vertex. OBJ gives UVs per face corner ("f v/vt ..."), so
// a vertex has one UV only when all its corners agree; seams (one vertex, two UVs) are
// refused rather than averaged, since an average across a seam lands elsewhere in the
// texture.
#include <string>
#include <vector>

#include "absl/strings/ascii.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "cmaps/base/status_macros.h"
#include "transfer/attribute_readers.h"

namespace cmaps::cli {
namespace {

struct ObjUvData {
  int64_t vertices = 0;
  std::vector<double> uvs;  // 2 per "vt"
  // Per vertex, the vt index its corners name (-1: none yet), and whether any face
  // names a vt at all.
  std::vector<int64_t> vertex_uv;
  bool faces_name_uvs = false;
};

// A 1-based or negative (relative) OBJ index to 0-based; -1 when out of range.
int64_t Resolve(absl::string_view text, int64_t count) {
  int64_t index = 0;
  if (!absl::SimpleAtoi(text, &index) || index == 0) return -1;
  index = index > 0 ? index - 1 : count + index;
  return index >= 0 && index < count ? index : -1;
}

bool SameUv(const ObjUvData& data, int64_t a, int64_t b) {
  return a == b || (data.uvs[2 * a] == data.uvs[2 * b] &&
                    data.uvs[2 * a + 1] == data.uvs[2 * b + 1]);
}

absl::Status TakeFace(const std::vector<absl::string_view>& words,
                      const std::string& where, ObjUvData& data) {
  for (size_t k = 1; k < words.size(); ++k) {
    const std::vector<absl::string_view> parts = absl::StrSplit(words[k], '/');
    const int64_t v = Resolve(parts[0], data.vertices);
    if (v < 0)
      return absl::InvalidArgumentError(absl::StrCat(where, ": bad vertex index"));
    if (data.vertex_uv.size() < static_cast<size_t>(data.vertices))
      data.vertex_uv.resize(data.vertices, -1);
    if (parts.size() < 2 || parts[1].empty()) continue;
    const int64_t t = Resolve(parts[1], static_cast<int64_t>(data.uvs.size() / 2));
    if (t < 0) return absl::InvalidArgumentError(absl::StrCat(where, ": bad vt index"));
    data.faces_name_uvs = true;
    int64_t& uv = data.vertex_uv[v];
    if (uv >= 0 && !SameUv(data, uv, t)) {
      return absl::InvalidArgumentError(
          absl::StrCat(where, ": vertex ", v,
                       " has two different UVs (a texture seam), so no single "
                       "UV per vertex; give the UVs as a CSV (vertex,u,v) instead"));
    }
    uv = t;
  }
  return absl::OkStatus();
}

absl::StatusOr<ObjUvData> Scan(absl::string_view bytes, const std::string& file) {
  ObjUvData data;
  int number = 0;
  for (absl::string_view line : absl::StrSplit(bytes, '\n')) {
    ++number;
    const absl::string_view text =
        absl::StripAsciiWhitespace(line.substr(0, line.find('#')));
    const std::vector<absl::string_view> words =
        absl::StrSplit(text, absl::ByAnyChar(" \t"), absl::SkipEmpty());
    if (words.empty()) continue;
    const std::string where = absl::StrCat(file, ":", number);
    if (words[0] == "v") {
      ++data.vertices;
    } else if (words[0] == "vt") {
      double u = 0, v = 0;
      if (words.size() < 2 || !absl::SimpleAtod(words[1], &u) ||
          (words.size() > 2 && !absl::SimpleAtod(words[2], &v))) {
        return absl::InvalidArgumentError(absl::StrCat(where, ": bad vt"));
      }
      data.uvs.push_back(u);
      data.uvs.push_back(v);
    } else if (words[0] == "f") {
      CMAPS_RETURN_IF_ERROR(TakeFace(words, where, data));
    }
  }
  data.vertex_uv.resize(data.vertices, -1);
  return data;
}

}  // namespace

absl::StatusOr<AttributeChannel> ReadObjUvs(const std::filesystem::path& path,
                                            absl::string_view bytes) {
  const std::string file = path.filename().string();
  absl::StatusOr<ObjUvData> data = Scan(bytes, file);
  if (!data.ok()) return data.status();
  const int64_t num_uvs = static_cast<int64_t>(data->uvs.size() / 2);
  if (num_uvs == 0)
    return absl::InvalidArgumentError(absl::StrCat(file, ": no vt lines"));
  if (!data->faces_name_uvs && num_uvs != data->vertices) {
    return absl::InvalidArgumentError(
        absl::StrCat(file, ": no face names a vt, and there are ", num_uvs,
                     " vt lines for ", data->vertices, " vertices"));
  }
  AttributeChannel channel{"uv", AttributeKind::kUv, 2, {}, {}};
  channel.values.assign(2 * data->vertices, 0.0);
  for (int64_t v = 0; v < data->vertices; ++v) {
    const int64_t t = data->faces_name_uvs ? data->vertex_uv[v] : v;
    if (t < 0) continue;  // a vertex in no face: (0, 0)
    channel.values[2 * v] = data->uvs[2 * t];
    channel.values[2 * v + 1] = data->uvs[2 * t + 1];
  }
  return channel;
}

}  // namespace cmaps::cli
