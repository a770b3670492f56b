// Wavefront OBJ: "v x y z [w | r g b]" and "f i[/t][/n] ..." statements, 1-based ids
// (negative ones count back from the last vertex so far), '#' comments, trailing
// backslash continuation. Every other statement (vt, vn, g, o, s, usemtl, mtllib, l,
// p, free-form geometry) is ignored; no other file is opened.
#include "mesh/internal/obj_reader.h"

#include <cstdint>
#include <vector>

#include "absl/strings/str_cat.h"
#include "cmaps/base/status_macros.h"
#include "mesh/internal/text_scanner.h"

namespace cmaps::mesh_internal {
namespace {

absl::Status ReadVertex(TextScanner& scanner, MeshBuilder* builder) {
  double xyz[3];
  for (double& c : xyz) {
    const absl::string_view t = scanner.TokenOnLine();
    if (t.empty()) {
      return ErrorAtLine(scanner, absl::StrCat("vertex ", builder->num_vertices(),
                                               " has fewer than 3 coordinates"));
    }
    if (!ParseDouble(t, &c)) {
      return ErrorAtLine(scanner, absl::StrCat("vertex ", builder->num_vertices(), ": ",
                                               Quote(t), " is not a number"));
    }
  }
  if (absl::Status s = builder->AddVertex(xyz[0], xyz[1], xyz[2]); !s.ok()) {
    return AtLine(scanner, s);
  }
  return absl::OkStatus();
}

// Fills `ids` (0-based) from the corners of an "f" statement.
absl::Status ReadFace(TextScanner& scanner, const MeshBuilder& builder,
                      std::vector<int64_t>* ids) {
  ids->clear();
  const int64_t face = builder.num_input_faces();
  for (absl::string_view corner = scanner.TokenOnLine(); !corner.empty();
       corner = scanner.TokenOnLine()) {
    const absl::string_view index = corner.substr(0, corner.find('/'));
    int64_t value = 0;
    if (!ParseInt64(index, &value) || value == 0) {
      return ErrorAtLine(scanner, absl::StrCat("face ", face, ": ", Quote(corner),
                                               " is not a vertex reference"));
    }
    if (value < 0) {
      // Relative: -1 is the last vertex defined so far.
      const int64_t id = builder.num_vertices() + value;
      if (id < 0) {
        return ErrorAtLine(
            scanner,
            absl::StrCat("face ", face, ": relative index ", value, " but only ",
                         builder.num_vertices(), " vertices are defined so far"));
      }
      ids->push_back(id);
    } else {
      ids->push_back(value - 1);
    }
  }
  return absl::OkStatus();
}

}  // namespace

absl::Status ReadObj(absl::string_view data, MeshBuilder* builder) {
  builder->set_format("obj");
  size_t nul = 0;
  if (FindNul(data, &nul)) {
    return absl::InvalidArgumentError(
        absl::StrCat("not a text OBJ file (NUL byte at offset ", nul, ")"));
  }
  TextScanner scanner(data, '#', /*backslash_continues=*/true);
  std::vector<int64_t> ids;
  while (scanner.SkipBlankLines()) {
    const absl::string_view keyword = scanner.TokenOnLine();
    if (keyword == "v") {
      CMAPS_RETURN_IF_ERROR(ReadVertex(scanner, builder));
    } else if (keyword == "f") {
      CMAPS_RETURN_IF_ERROR(ReadFace(scanner, *builder, &ids));
      if (absl::Status s = builder->AddFace(ids); !s.ok()) return AtLine(scanner, s);
    }
    scanner.NextLine();
  }
  if (builder->num_vertices() == 0 && builder->num_input_faces() == 0) {
    return absl::InvalidArgumentError("no \"v\" or \"f\" statement (not an OBJ mesh?)");
  }
  // Faces may refer to vertices defined further down, so ids are checked at the end
  // (reported 0-based: file id minus one).
  return builder->Finish();
}

}  // namespace cmaps::mesh_internal
