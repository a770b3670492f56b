// PLY (ascii, binary_little_endian, binary_big_endian): a header of elements and their
// properties, then each element's records in header order. cmaps reads x/y/z of
// "vertex" and the index list of "face"; every other element and property is skipped.
#include "mesh/internal/ply_reader.h"

#include <algorithm>
#include <bit>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "cmaps/base/status_macros.h"
#include "mesh/internal/text_scanner.h"

namespace cmaps::mesh_internal {
namespace {

enum class Type { kInt8, kUint8, kInt16, kUint16, kInt32, kUint32, kFloat32, kFloat64 };

int SizeOf(Type type) {
  switch (type) {
    case Type::kInt8:
    case Type::kUint8:
      return 1;
    case Type::kInt16:
    case Type::kUint16:
      return 2;
    case Type::kInt32:
    case Type::kUint32:
    case Type::kFloat32:
      return 4;
    case Type::kFloat64:
      return 8;
  }
  return 8;
}

bool IsInteger(Type type) { return type != Type::kFloat32 && type != Type::kFloat64; }

bool ParseType(absl::string_view name, Type* type) {
  static constexpr struct {
    absl::string_view name;
    Type type;
  } kTypes[] = {
      {"char", Type::kInt8},      {"int8", Type::kInt8},       {"uchar", Type::kUint8},
      {"uint8", Type::kUint8},    {"short", Type::kInt16},     {"int16", Type::kInt16},
      {"ushort", Type::kUint16},  {"uint16", Type::kUint16},   {"int", Type::kInt32},
      {"int32", Type::kInt32},    {"uint", Type::kUint32},     {"uint32", Type::kUint32},
      {"float", Type::kFloat32},  {"float32", Type::kFloat32}, {"double", Type::kFloat64},
      {"float64", Type::kFloat64}};
  for (const auto& t : kTypes) {
    if (t.name == name) {
      *type = t.type;
      return true;
    }
  }
  return false;
}

struct Property {
  std::string name;
  bool is_list = false;
  Type count_type = Type::kUint8;  // lists only
  Type type = Type::kFloat32;      // the scalar, or the list items
};

struct Element {
  std::string name;
  int64_t count = 0;
  std::vector<Property> properties;
};

enum class Encoding { kAscii, kLittleEndian, kBigEndian };

struct Header {
  Encoding encoding = Encoding::kAscii;
  std::vector<Element> elements;
  size_t body_offset = 0;  // first byte after the end_header line
  int body_line = 0;       // line number of that byte
};

absl::Status HeaderError(int line, absl::string_view message) {
  return absl::InvalidArgumentError(absl::StrCat("header line ", line, ": ", message));
}

absl::Status ParseHeader(absl::string_view data, Header* header) {
  size_t pos = 0;
  int line = 0;
  bool have_format = false;
  while (true) {
    if (pos >= data.size()) {
      return absl::InvalidArgumentError(
          line == 0 ? "empty file" : "no end_header line (truncated header?)");
    }
    size_t end = data.find('\n', pos);
    if (end == absl::string_view::npos) end = data.size();
    absl::string_view text = data.substr(pos, end - pos);
    if (!text.empty() && text.back() == '\r') text.remove_suffix(1);
    pos = std::min(end + 1, data.size());
    ++line;
    if (line == 1) {
      if (text != "ply")
        return absl::InvalidArgumentError("not a PLY file (no 'ply' line)");
      continue;
    }
    const std::vector<absl::string_view> words =
        absl::StrSplit(text, absl::ByAnyChar(" \t"), absl::SkipEmpty());
    if (words.empty()) continue;
    const absl::string_view keyword = words[0];
    if (keyword == "comment" || keyword == "obj_info") continue;
    if (keyword == "end_header") {
      if (!have_format) return HeaderError(line, "no format line before end_header");
      header->body_offset = pos;
      header->body_line = line + 1;
      return absl::OkStatus();
    }
    if (keyword == "format") {
      if (words.size() != 3)
        return HeaderError(line, "expected \"format <encoding> 1.0\"");
      if (words[1] == "ascii") {
        header->encoding = Encoding::kAscii;
      } else if (words[1] == "binary_little_endian") {
        header->encoding = Encoding::kLittleEndian;
      } else if (words[1] == "binary_big_endian") {
        header->encoding = Encoding::kBigEndian;
      } else {
        return HeaderError(line, absl::StrCat("unknown format ", Quote(words[1])));
      }
      have_format = true;
    } else if (keyword == "element") {
      Element element;
      if (words.size() != 3 || !ParseInt64(words[2], &element.count) ||
          element.count < 0) {
        return HeaderError(line, "expected \"element <name> <count>\" with count >= 0");
      }
      element.name = std::string(words[1]);
      header->elements.push_back(std::move(element));
    } else if (keyword == "property") {
      if (header->elements.empty())
        return HeaderError(line, "property before any element");
      Property property;
      bool ok = false;
      if (words.size() == 3) {
        ok = ParseType(words[1], &property.type);
        property.name = std::string(words[2]);
      } else if (words.size() == 5 && words[1] == "list") {
        property.is_list = true;
        ok = ParseType(words[2], &property.count_type) &&
             IsInteger(property.count_type) && ParseType(words[3], &property.type);
        property.name = std::string(words[4]);
      }
      if (!ok) {
        return HeaderError(line,
                           "expected \"property <type> <name>\" or \"property list "
                           "<integer type> <type> <name>\"");
      }
      header->elements.back().properties.push_back(std::move(property));
    } else {
      return HeaderError(line, absl::StrCat("unknown keyword ", Quote(keyword)));
    }
  }
}

// Values from an ascii body: one token each, across lines.
class AsciiSource {
 public:
  AsciiSource(absl::string_view body, int first_line)
      : scanner_(body), first_line_(first_line) {}

  bool ReadDouble(Type, double* value) {
    const absl::string_view t = Next();
    if (t.empty()) return false;
    if (!ParseDouble(t, value)) return Fail(t, "a number");
    return true;
  }
  bool ReadInt(Type, int64_t* value) {
    const absl::string_view t = Next();
    if (t.empty()) return false;
    if (!ParseInt64(t, value)) return Fail(t, "an integer");
    return true;
  }
  bool CanHoldList(int64_t, Type) { return true; }  // items are read one at a time
  bool Skip(Type, int64_t count) {
    for (int64_t i = 0; i < count; ++i) {
      if (Next().empty()) return false;
    }
    return true;
  }
  bool AtEnd() { return scanner_.Token().empty(); }
  int64_t remaining() const { return static_cast<int64_t>(scanner_.remaining()); }
  // Why the last read failed: empty when the data ran out.
  const std::string& error() const { return error_; }

 private:
  absl::string_view Next() { return scanner_.Token(); }
  bool Fail(absl::string_view token, absl::string_view expected) {
    error_ = absl::StrCat("line ", first_line_ + scanner_.line() - 1, ": ", Quote(token),
                          " is not ", expected);
    return false;
  }

  TextScanner scanner_;
  int first_line_;
  std::string error_;
};

// Values from a binary body, bounds-checked, swapped to the host's byte order.
class BinarySource {
 public:
  BinarySource(absl::string_view body, bool big_endian)
      : body_(body), swap_(big_endian != (std::endian::native == std::endian::big)) {}

  bool ReadDouble(Type type, double* value) {
    unsigned char raw[8];
    if (!Load(type, raw)) return false;
    switch (type) {
      case Type::kFloat32: {
        float f;
        std::memcpy(&f, raw, 4);
        *value = f;
        return true;
      }
      case Type::kFloat64:
        std::memcpy(value, raw, 8);
        return true;
      default:
        *value = static_cast<double>(AsInteger(type, raw));
        return true;
    }
  }
  bool ReadInt(Type type, int64_t* value) {
    unsigned char raw[8];
    if (!Load(type, raw)) return false;
    *value = AsInteger(type, raw);
    return true;
  }
  // A list of `count` items fits in what is left (checked before reading any).
  bool CanHoldList(int64_t count, Type type) {
    return count >= 0 && count <= remaining() / SizeOf(type);
  }
  bool Skip(Type type, int64_t count) {
    if (!CanHoldList(count, type)) return false;
    pos_ += static_cast<size_t>(count * SizeOf(type));
    return true;
  }
  bool AtEnd() const { return pos_ == body_.size(); }
  int64_t remaining() const { return static_cast<int64_t>(body_.size() - pos_); }
  const std::string& error() const { return error_; }  // always empty: only truncation

 private:
  bool Load(Type type, unsigned char* raw) {
    const int size = SizeOf(type);
    if (remaining() < size) return false;
    std::memcpy(raw, body_.data() + pos_, size);
    if (swap_) std::reverse(raw, raw + size);
    pos_ += size;
    return true;
  }
  static int64_t AsInteger(Type type, const unsigned char* raw) {
    switch (type) {
      case Type::kInt8:
        return static_cast<int8_t>(raw[0]);
      case Type::kUint8:
        return raw[0];
      case Type::kInt16: {
        int16_t v;
        std::memcpy(&v, raw, 2);
        return v;
      }
      case Type::kUint16: {
        uint16_t v;
        std::memcpy(&v, raw, 2);
        return v;
      }
      case Type::kInt32: {
        int32_t v;
        std::memcpy(&v, raw, 4);
        return v;
      }
      case Type::kUint32: {
        uint32_t v;
        std::memcpy(&v, raw, 4);
        return v;
      }
      default:
        return 0;  // float types never reach here (checked in the header)
    }
  }

  absl::string_view body_;
  size_t pos_ = 0;
  bool swap_;
  std::string error_;
};

// Which properties of the vertex and face elements cmaps reads.
struct Layout {
  int vertex_element = -1;
  int face_element = -1;
  int xyz[3] = {-1, -1, -1};  // property indices in the vertex element
  int face_indices = -1;      // property index in the face element
};

absl::Status FindLayout(const Header& header, Layout* layout) {
  for (int e = 0; e < static_cast<int>(header.elements.size()); ++e) {
    const Element& element = header.elements[e];
    int* slot = element.name == "vertex" ? &layout->vertex_element
                : element.name == "face" ? &layout->face_element
                                         : nullptr;
    if (slot == nullptr) continue;
    if (*slot != -1) {
      return absl::InvalidArgumentError(
          absl::StrCat("two \"", element.name, "\" elements"));
    }
    *slot = e;
  }
  if (layout->vertex_element < 0) return absl::InvalidArgumentError("no vertex element");
  if (layout->face_element < 0) {
    return absl::InvalidArgumentError("no face element (a point cloud, not a mesh)");
  }
  const Element& vertex = header.elements[layout->vertex_element];
  for (int p = 0; p < static_cast<int>(vertex.properties.size()); ++p) {
    const Property& property = vertex.properties[p];
    const int axis = property.name == "x"   ? 0
                     : property.name == "y" ? 1
                     : property.name == "z" ? 2
                                            : -1;
    if (axis < 0) continue;
    if (property.is_list) {
      return absl::InvalidArgumentError(
          absl::StrCat("vertex property ", property.name, " is a list"));
    }
    layout->xyz[axis] = p;
  }
  if (layout->xyz[0] < 0 || layout->xyz[1] < 0 || layout->xyz[2] < 0) {
    return absl::InvalidArgumentError("the vertex element lacks property x, y or z");
  }
  const Element& face = header.elements[layout->face_element];
  for (int p = 0; p < static_cast<int>(face.properties.size()); ++p) {
    const Property& property = face.properties[p];
    if (property.name == "vertex_indices" || property.name == "vertex_index") {
      if (!property.is_list || !IsInteger(property.type)) {
        return absl::InvalidArgumentError(
            absl::StrCat("face property ", property.name, " is not a list of integers"));
      }
      layout->face_indices = p;
    }
  }
  if (layout->face_indices < 0) {
    return absl::InvalidArgumentError("the face element lacks a vertex_indices list");
  }
  return absl::OkStatus();
}

// The fewest bytes a record of `element` takes: exact sizes for binary scalars, the
// count alone for binary lists (they may be empty), "0 " per value for ascii.
int64_t MinRecordBytes(const Element& element, Encoding encoding) {
  int64_t bytes = 0;
  for (const Property& p : element.properties) {
    if (encoding == Encoding::kAscii) {
      bytes += 2;
    } else {
      bytes += SizeOf(p.is_list ? p.count_type : p.type);
    }
  }
  return bytes;
}

template <typename Source>
absl::Status ReadBody(const Header& header, const Layout& layout, Source& source,
                      MeshBuilder* builder) {
  std::vector<int64_t> ids;
  for (int e = 0; e < static_cast<int>(header.elements.size()); ++e) {
    const Element& element = header.elements[e];
    if (element.properties.empty()) continue;  // no data at all, whatever the count
    const bool is_vertex = e == layout.vertex_element;
    const bool is_face = e == layout.face_element;
    const std::string what = is_vertex ? "vertex" : is_face ? "face" : element.name;
    for (int64_t i = 0; i < element.count; ++i) {
      auto failure = [&]() {
        if (!source.error().empty()) {
          return absl::InvalidArgumentError(
              absl::StrCat(what, " ", i, ": ", source.error()));
        }
        return absl::InvalidArgumentError(absl::StrCat(
            "truncated: the file ends in ", what, " ", i, " of ", element.count));
      };
      double xyz[3] = {0, 0, 0};
      for (int p = 0; p < static_cast<int>(element.properties.size()); ++p) {
        const Property& property = element.properties[p];
        if (property.is_list) {
          int64_t count = 0;
          if (!source.ReadInt(property.count_type, &count)) return failure();
          if (count < 0) {
            return absl::InvalidArgumentError(
                absl::StrCat(what, " ", i, ": negative list size ", count));
          }
          if (!source.CanHoldList(count, property.type)) {
            return absl::InvalidArgumentError(
                absl::StrCat("truncated: ", what, " ", i, " of ", element.count,
                             " declares a list of ", count, " items but only ",
                             source.remaining(), " bytes remain"));
          }
          if (is_face && p == layout.face_indices) {
            ids.clear();  // filled item by item: never sized from `count`
            for (int64_t k = 0; k < count; ++k) {
              int64_t id = 0;
              if (!source.ReadInt(property.type, &id)) return failure();
              ids.push_back(id);
            }
          } else if (!source.Skip(property.type, count)) {
            return failure();
          }
        } else if (is_vertex &&
                   (p == layout.xyz[0] || p == layout.xyz[1] || p == layout.xyz[2])) {
          const int axis = p == layout.xyz[0] ? 0 : p == layout.xyz[1] ? 1 : 2;
          if (!source.ReadDouble(property.type, &xyz[axis])) return failure();
        } else if (!source.Skip(property.type, 1)) {
          return failure();
        }
      }
      if (is_vertex) {
        CMAPS_RETURN_IF_ERROR(builder->AddVertex(xyz[0], xyz[1], xyz[2]));
      } else if (is_face) {
        CMAPS_RETURN_IF_ERROR(builder->AddFace(ids));
      }
    }
  }
  if (!source.AtEnd()) {
    return absl::InvalidArgumentError("unexpected data after the last element");
  }
  return absl::OkStatus();
}

}  // namespace

absl::Status ReadPly(absl::string_view data, MeshBuilder* builder) {
  Header header;
  CMAPS_RETURN_IF_ERROR(ParseHeader(data, &header));
  builder->set_format(header.encoding == Encoding::kAscii ? "ply ascii"
                      : header.encoding == Encoding::kLittleEndian
                          ? "ply binary_little_endian"
                          : "ply binary_big_endian");
  Layout layout;
  CMAPS_RETURN_IF_ERROR(FindLayout(header, &layout));
  const absl::string_view body = data.substr(header.body_offset);
  const bool ascii = header.encoding == Encoding::kAscii;
  if (ascii) {
    size_t nul = 0;
    if (FindNul(body, &nul)) {
      return absl::InvalidArgumentError(absl::StrCat(
          "NUL byte at offset ", header.body_offset + nul, " in an ascii PLY body"));
    }
  }

  std::vector<std::string> names;  // DeclaredRecords holds views into these
  names.reserve(header.elements.size());
  std::vector<DeclaredRecords> declared;
  for (int e = 0; e < static_cast<int>(header.elements.size()); ++e) {
    const Element& element = header.elements[e];
    names.push_back(e == layout.vertex_element ? "vertices"
                    : e == layout.face_element
                        ? "faces"
                        : absl::StrCat("\"", element.name, "\" records"));
    declared.push_back(
        {names.back(), element.count, MinRecordBytes(element, header.encoding)});
  }
  // +1 for ascii: the last value may lack its separator.
  CMAPS_RETURN_IF_ERROR(
      CheckDeclaredCounts(declared, static_cast<int64_t>(body.size()) + (ascii ? 1 : 0)));
  const int64_t num_vertices = header.elements[layout.vertex_element].count;
  const int64_t num_faces = header.elements[layout.face_element].count;
  CMAPS_RETURN_IF_ERROR(builder->CheckLimits(num_vertices, num_faces));
  builder->Reserve(num_vertices, num_faces);

  absl::Status status;
  if (ascii) {
    AsciiSource source(body, header.body_line);
    status = ReadBody(header, layout, source, builder);
  } else {
    BinarySource source(body, header.encoding == Encoding::kBigEndian);
    status = ReadBody(header, layout, source, builder);
  }
  if (!status.ok()) return status;
  return builder->Finish();
}

}  // namespace cmaps::mesh_internal
