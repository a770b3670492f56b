// ascii OFF: [keyword] counts "nV nF [nE]", then one vertex per line (x y z, anything
// after ignored: normals, colours, texture coordinates of the ST/C/N variants), then one
// face per line ("k i1 ... ik", anything after ignored: colours). '#' starts a comment.
#include "mesh/internal/off_reader.h"

#include <cstdint>
#include <string>
#include <vector>

#include "absl/strings/ascii.h"
#include "absl/strings/str_cat.h"
#include "cmaps/base/status_macros.h"
#include "mesh/internal/text_scanner.h"

namespace cmaps::mesh_internal {
namespace {

// The fewest bytes a record can take: "0 0 0\n" and "3 0 0 0\n".
constexpr int64_t kMinVertexBytes = 6;
constexpr int64_t kMinFaceBytes = 8;

// "[ST][C][N][4][n]OFF": true if `token` is an OFF keyword; `*dimension_ok` false for
// the 4OFF and nOFF variants (homogeneous or n-dimensional vertices).
bool IsOffKeyword(absl::string_view token, bool* dimension_ok) {
  *dimension_ok = true;
  if (token.size() >= 2 && token.substr(0, 2) == "ST") token.remove_prefix(2);
  if (!token.empty() && token[0] == 'C') token.remove_prefix(1);
  if (!token.empty() && token[0] == 'N') token.remove_prefix(1);
  for (const char variant : {'4', 'n'}) {
    if (!token.empty() && token[0] == variant) {
      token.remove_prefix(1);
      *dimension_ok = false;
    }
  }
  return token == "OFF";
}

}  // namespace

absl::Status ReadOff(absl::string_view data, MeshBuilder* builder) {
  builder->set_format("off ascii");
  size_t nul = 0;
  if (FindNul(data, &nul)) {
    return absl::InvalidArgumentError(
        absl::StrCat("not a text OFF file (NUL byte at offset ", nul,
                     "; binary OFF is not supported)"));
  }
  TextScanner scanner(data, '#');
  if (!scanner.SkipBlankLines()) {
    return absl::InvalidArgumentError(
        "no OFF header (the file holds only blanks or comments)");
  }

  // Header: the keyword is optional; the counts may follow it on the same line.
  std::vector<absl::string_view> counts;
  absl::string_view token = scanner.TokenOnLine();
  bool dimension_ok = true;
  if (IsOffKeyword(token, &dimension_ok)) {
    if (!dimension_ok) {
      return ErrorAtLine(
          scanner, absl::StrCat(Quote(token), " (non-3D vertices) is not supported"));
    }
    absl::string_view next = scanner.TokenOnLine();
    if (absl::AsciiStrToUpper(next) == "BINARY") {
      return ErrorAtLine(scanner, "binary OFF is not supported (use ascii OFF or PLY)");
    }
    if (next.empty()) {
      scanner.NextLine();
      if (!scanner.SkipBlankLines()) {
        return absl::InvalidArgumentError("file ends before the vertex and face counts");
      }
      next = scanner.TokenOnLine();
    }
    token = next;
  } else {
    int64_t ignored = 0;
    if (!ParseInt64(token, &ignored)) {
      return ErrorAtLine(scanner,
                         absl::StrCat("not an OFF file: starts with ", Quote(token)));
    }
  }
  for (; !token.empty(); token = scanner.TokenOnLine()) counts.push_back(token);
  int64_t num_vertices = -1;
  int64_t num_faces = -1;
  int64_t ignored_edges = 0;
  if (counts.size() < 2 || counts.size() > 3 || !ParseInt64(counts[0], &num_vertices) ||
      !ParseInt64(counts[1], &num_faces) ||
      (counts.size() == 3 && !ParseInt64(counts[2], &ignored_edges)) ||
      num_vertices < 0 || num_faces < 0) {
    return ErrorAtLine(scanner,
                       "expected the counts \"vertices faces [edges]\" as "
                       "non-negative integers");
  }
  scanner.NextLine();

  // +1: the last line may lack its newline.
  const DeclaredRecords declared[] = {{"vertices", num_vertices, kMinVertexBytes},
                                      {"faces", num_faces, kMinFaceBytes}};
  CMAPS_RETURN_IF_ERROR(
      CheckDeclaredCounts(declared, static_cast<int64_t>(scanner.remaining()) + 1));
  CMAPS_RETURN_IF_ERROR(builder->CheckLimits(num_vertices, num_faces));
  builder->Reserve(num_vertices, num_faces);

  for (int64_t v = 0; v < num_vertices; ++v) {
    if (!scanner.SkipBlankLines()) {
      return absl::InvalidArgumentError(absl::StrCat("truncated: the file ends after ", v,
                                                     " of ", num_vertices, " vertices"));
    }
    double xyz[3];
    for (double& c : xyz) {
      const absl::string_view t = scanner.TokenOnLine();
      if (t.empty()) {
        return ErrorAtLine(scanner,
                           absl::StrCat("vertex ", v, " has fewer than 3 coordinates"));
      }
      if (!ParseDouble(t, &c)) {
        return ErrorAtLine(
            scanner, absl::StrCat("vertex ", v, ": ", Quote(t), " is not a number"));
      }
    }
    if (absl::Status s = builder->AddVertex(xyz[0], xyz[1], xyz[2]); !s.ok()) {
      return AtLine(scanner, s);
    }
    scanner.NextLine();
  }

  std::vector<int64_t> ids;
  for (int64_t f = 0; f < num_faces; ++f) {
    if (!scanner.SkipBlankLines()) {
      return absl::InvalidArgumentError(absl::StrCat("truncated: the file ends after ", f,
                                                     " of ", num_faces, " faces"));
    }
    int64_t size = 0;
    const absl::string_view t = scanner.TokenOnLine();
    if (!ParseInt64(t, &size) || size < 0) {
      return ErrorAtLine(
          scanner, absl::StrCat("face ", f, ": ", Quote(t), " is not a vertex count"));
    }
    ids.clear();  // filled from tokens actually present: never sized from `size`
    for (int64_t j = 0; j < size; ++j) {
      const absl::string_view id = scanner.TokenOnLine();
      if (id.empty()) {
        return ErrorAtLine(scanner, absl::StrCat("face ", f, " declares ", size,
                                                 " vertices but its line holds ", j));
      }
      int64_t value = 0;
      if (!ParseInt64(id, &value)) {
        return ErrorAtLine(
            scanner, absl::StrCat("face ", f, ": ", Quote(id), " is not a vertex id"));
      }
      ids.push_back(value);
    }
    if (absl::Status s = builder->AddFace(ids); !s.ok()) return AtLine(scanner, s);
    scanner.NextLine();
  }
  if (scanner.SkipBlankLines()) {
    return ErrorAtLine(scanner, absl::StrCat("unexpected data after the ", num_faces,
                                             " faces the header declares"));
  }
  return builder->Finish();
}

}  // namespace cmaps::mesh_internal
