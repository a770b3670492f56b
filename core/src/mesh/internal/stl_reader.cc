// STL, binary (80-byte header, uint32 little-endian triangle count n, then n records
// of 50 bytes: normal, 3 corners as float32, a 2-byte attribute) or ascii ("solid",
// then "facet normal nx ny nz / outer loop / vertex x y z ... / endloop / endfacet",
// "endsolid"). Corners at exactly equal positions are merged into one vertex.
#include "mesh/internal/stl_reader.h"

#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <vector>

#include "absl/container/flat_hash_map.h"
#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "cmaps/base/status_macros.h"
#include "mesh/internal/text_scanner.h"

namespace cmaps::mesh_internal {
namespace {

constexpr int64_t kBinaryHeaderBytes = 84;
constexpr int64_t kBinaryTriangleBytes = 50;

// Gives each distinct position one vertex id, in order of first appearance.
class CornerMerger {
 public:
  explicit CornerMerger(MeshBuilder* builder) : builder_(builder) {}

  absl::Status Add(double x, double y, double z, int64_t* id) {
    if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z)) {
      // Checked before the lookup: NaN compares unequal to itself.
      return absl::InvalidArgumentError(absl::StrCat(
          "corner ", corners_, " has a non-finite coordinate (", x, " ", y, " ", z, ")"));
    }
    ++corners_;
    // + 0.0 turns -0.0 into +0.0: the same position, so the same vertex.
    const std::array<uint64_t, 3> key = {std::bit_cast<uint64_t>(x + 0.0),
                                         std::bit_cast<uint64_t>(y + 0.0),
                                         std::bit_cast<uint64_t>(z + 0.0)};
    const auto [it, inserted] = ids_.try_emplace(key, builder_->num_vertices());
    if (inserted) {
      CMAPS_RETURN_IF_ERROR(builder_->AddVertex(x, y, z));
    }
    *id = it->second;
    return absl::OkStatus();
  }
  int64_t merged() const { return corners_ - builder_->num_vertices(); }

 private:
  MeshBuilder* builder_;
  absl::flat_hash_map<std::array<uint64_t, 3>, int64_t> ids_;
  int64_t corners_ = 0;
};

bool IsText(absl::string_view data) {
  for (const char c : data) {
    const unsigned char u = static_cast<unsigned char>(c);
    if (u >= 0x7f ||
        (u < 0x20 && c != '\n' && c != '\r' && c != '\t' && c != '\f' && c != '\v')) {
      return false;
    }
  }
  return true;
}

bool StartsWithSolid(absl::string_view data) {
  const absl::string_view stripped = absl::StripLeadingAsciiWhitespace(data);
  return absl::StartsWithIgnoreCase(stripped, "solid") &&
         (stripped.size() == 5 ||
          absl::ascii_isspace(static_cast<unsigned char>(stripped[5])));
}

// Binary STL is little-endian.
uint32_t ReadUint32(const char* p) {
  const auto* b = reinterpret_cast<const unsigned char*>(p);
  return uint32_t{b[0]} | uint32_t{b[1]} << 8 | uint32_t{b[2]} << 16 |
         uint32_t{b[3]} << 24;
}

float ReadFloat(const char* p) { return std::bit_cast<float>(ReadUint32(p)); }

absl::Status ReadBinary(absl::string_view data, int64_t triangles, MeshBuilder* builder) {
  builder->set_format("stl binary");
  CMAPS_RETURN_IF_ERROR(builder->CheckLimits(0, triangles));
  // The count is exact (checked by the caller). A closed surface has about half as
  // many vertices as triangles; the vertex array grows if there are more.
  builder->Reserve(triangles / 2 + 3, triangles);
  CornerMerger merger(builder);
  int64_t ids[3];
  for (int64_t t = 0; t < triangles; ++t) {
    const char* record = data.data() + kBinaryHeaderBytes + t * kBinaryTriangleBytes;
    for (int c = 0; c < 3; ++c) {
      const char* p = record + 12 * (c + 1);  // skip the normal
      if (absl::Status s =
              merger.Add(ReadFloat(p), ReadFloat(p + 4), ReadFloat(p + 8), &ids[c]);
          !s.ok()) {
        return absl::Status(s.code(), absl::StrCat("triangle ", t, ": ", s.message()));
      }
    }
    CMAPS_RETURN_IF_ERROR(builder->AddFace(ids));
  }
  builder->set_merged_corners(merger.merged());
  return builder->Finish();
}

bool Is(absl::string_view token, absl::string_view keyword) {
  return absl::EqualsIgnoreCase(token, keyword);
}

absl::Status ReadAscii(absl::string_view data, MeshBuilder* builder) {
  builder->set_format("stl ascii");
  TextScanner scanner(data);
  CornerMerger merger(builder);
  std::vector<int64_t> ids;
  auto expect = [&](absl::string_view keyword) {
    const absl::string_view t = scanner.Token();
    if (Is(t, keyword)) return absl::OkStatus();
    return ErrorAtLine(scanner,
                       absl::StrCat("expected \"", keyword, "\", found ",
                                    t.empty() ? "the end of the file" : Quote(t)));
  };
  int solids = 0;
  while (true) {
    const absl::string_view first = scanner.Token();
    if (first.empty()) break;
    if (!Is(first, "solid")) {
      return ErrorAtLine(scanner,
                         absl::StrCat("expected \"solid\", found ", Quote(first)));
    }
    ++solids;
    scanner.NextLine();  // the solid's name
    while (true) {
      const absl::string_view t = scanner.Token();
      if (Is(t, "endsolid")) {
        scanner.NextLine();
        break;
      }
      if (!Is(t, "facet")) {
        return ErrorAtLine(scanner,
                           absl::StrCat("expected \"facet\" or \"endsolid\", found ",
                                        t.empty() ? "the end of the file" : Quote(t)));
      }
      // "normal nx ny nz": the values are not used (cmaps computes its own normals).
      CMAPS_RETURN_IF_ERROR(expect("normal"));
      for (int i = 0; i < 3; ++i) {
        if (scanner.Token().empty()) {
          return ErrorAtLine(scanner, "the file ends inside a facet normal");
        }
      }
      CMAPS_RETURN_IF_ERROR(expect("outer"));
      CMAPS_RETURN_IF_ERROR(expect("loop"));
      ids.clear();
      absl::string_view word;
      while (Is(word = scanner.Token(), "vertex")) {
        double xyz[3];
        for (double& c : xyz) {
          const absl::string_view number = scanner.TokenOnLine();
          if (!ParseDouble(number, &c)) {
            return ErrorAtLine(
                scanner, absl::StrCat("expected a coordinate, found ",
                                      number.empty() ? "the line end" : Quote(number)));
          }
        }
        int64_t id = 0;
        if (absl::Status s = merger.Add(xyz[0], xyz[1], xyz[2], &id); !s.ok()) {
          return ErrorAtLine(scanner, s.message());
        }
        ids.push_back(id);
      }
      if (!Is(word, "endloop")) {
        return ErrorAtLine(
            scanner, absl::StrCat("expected \"vertex\" or \"endloop\", found ",
                                  word.empty() ? "the end of the file" : Quote(word)));
      }
      if (absl::Status s = builder->AddFace(ids); !s.ok()) {
        return absl::Status(s.code(),
                            absl::StrCat("line ", scanner.line(), ": ", s.message()));
      }
      CMAPS_RETURN_IF_ERROR(expect("endfacet"));
    }
  }
  if (solids == 0) return absl::InvalidArgumentError("no \"solid\" in the file");
  builder->set_merged_corners(merger.merged());
  return builder->Finish();
}

}  // namespace

absl::Status ReadStl(absl::string_view data, MeshBuilder* builder) {
  const int64_t size = static_cast<int64_t>(data.size());
  // Text that starts with "solid" is ascii; a binary header may also start with
  // "solid", but its float data is not text.
  if (StartsWithSolid(data) && IsText(data)) return ReadAscii(data, builder);
  if (size < kBinaryHeaderBytes) {
    return absl::InvalidArgumentError(absl::StrCat(
        "not an STL file: ", size, " bytes, no ascii \"solid\" and too short for the ",
        kBinaryHeaderBytes, "-byte binary header"));
  }
  const int64_t triangles = ReadUint32(data.data() + 80);
  const int64_t expected = kBinaryHeaderBytes + kBinaryTriangleBytes * triangles;
  if (expected != size) {
    return absl::InvalidArgumentError(absl::StrCat(
        "binary STL header declares ", triangles, " triangles (", expected,
        " bytes) but the file has ", size, " bytes",
        StartsWithSolid(data) ? "; not ascii STL either (it holds non-text bytes)" : ""));
  }
  return ReadBinary(data, triangles, builder);
}

}  // namespace cmaps::mesh_internal
