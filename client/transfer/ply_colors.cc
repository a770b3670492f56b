// PLY vertex colours: the header's elements are walked in order (elements before
// "vertex" are skipped record by record, lists included) and the vertex records'
// red/green/blue properties are kept.
#include <bit>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "absl/strings/ascii.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "transfer/attribute_readers.h"

namespace cmaps::cli {
namespace {

enum class Type { kInt8, kUint8, kInt16, kUint16, kInt32, kUint32, kFloat32, kFloat64 };

struct Property {
  std::string name;
  bool is_list = false;
  Type count_type = Type::kUint8;
  Type type = Type::kFloat32;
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
  size_t body = 0;  // offset of the first byte after "end_header\n"
};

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

absl::Status HeaderError(const std::string& file, int line, absl::string_view why) {
  return absl::InvalidArgumentError(absl::StrCat(file, ":", line, ": ", why));
}

absl::Status ParseProperty(const std::vector<absl::string_view>& words,
                           const std::string& file, int line, Element& element) {
  Property property;
  if (words.size() == 5 && words[1] == "list") {
    property.is_list = true;
    if (!ParseType(words[2], &property.count_type) ||
        !ParseType(words[3], &property.type))
      return HeaderError(file, line, "unknown list type");
    property.name = std::string(words[4]);
  } else if (words.size() == 3) {
    if (!ParseType(words[1], &property.type))
      return HeaderError(file, line, "unknown property type");
    property.name = std::string(words[2]);
  } else {
    return HeaderError(file, line, "malformed property line");
  }
  element.properties.push_back(std::move(property));
  return absl::OkStatus();
}

absl::StatusOr<Header> ParseHeader(absl::string_view bytes, const std::string& file) {
  Header header;
  size_t pos = 0;
  for (int line = 1;; ++line) {
    const size_t end = bytes.find('\n', pos);
    if (end == absl::string_view::npos) return HeaderError(file, line, "no end_header");
    const absl::string_view text =
        absl::StripAsciiWhitespace(bytes.substr(pos, end - pos));
    pos = end + 1;
    const std::vector<absl::string_view> words =
        absl::StrSplit(text, absl::ByAnyChar(" \t"), absl::SkipEmpty());
    if (line == 1) {
      if (text != "ply") return HeaderError(file, line, "not a PLY file");
    } else if (words.empty() || words[0] == "comment" || words[0] == "obj_info") {
      continue;
    } else if (words[0] == "format" && words.size() == 3) {
      if (words[1] == "ascii")
        header.encoding = Encoding::kAscii;
      else if (words[1] == "binary_little_endian")
        header.encoding = Encoding::kLittleEndian;
      else if (words[1] == "binary_big_endian")
        header.encoding = Encoding::kBigEndian;
      else
        return HeaderError(file, line, "unknown format");
    } else if (words[0] == "element" && words.size() == 3) {
      Element element{std::string(words[1]), 0, {}};
      if (!absl::SimpleAtoi(words[2], &element.count) || element.count < 0)
        return HeaderError(file, line, "bad element count");
      header.elements.push_back(std::move(element));
    } else if (words[0] == "property" && !header.elements.empty()) {
      if (absl::Status s = ParseProperty(words, file, line, header.elements.back());
          !s.ok())
        return s;
    } else if (words[0] == "end_header") {
      header.body = pos;
      return header;
    } else {
      return HeaderError(file, line, absl::StrCat("unexpected '", words[0], "'"));
    }
  }
}

// Values of the body, one at a time, whatever the encoding.
class BodyReader {
 public:
  BodyReader(absl::string_view body, Encoding encoding)
      : body_(body), encoding_(encoding) {}

  bool Next(Type type, double* value) {
    if (encoding_ == Encoding::kAscii) return NextText(value);
    const int size = SizeOf(type);
    if (pos_ + size > body_.size()) return false;
    unsigned char raw[8];
    std::memcpy(raw, body_.data() + pos_, size);
    pos_ += size;
    const bool swap = (encoding_ == Encoding::kBigEndian) ==
                      (std::endian::native == std::endian::little);
    if (swap) std::reverse(raw, raw + size);
    *value = Decode(type, raw);
    return true;
  }

 private:
  bool NextText(double* value) {
    while (pos_ < body_.size() && absl::ascii_isspace(body_[pos_])) ++pos_;
    const size_t start = pos_;
    while (pos_ < body_.size() && !absl::ascii_isspace(body_[pos_])) ++pos_;
    return pos_ > start && absl::SimpleAtod(body_.substr(start, pos_ - start), value);
  }

  static double Decode(Type type, const unsigned char* raw) {
    const auto as = [raw]<typename T>(T) {
      T v;
      std::memcpy(&v, raw, sizeof v);
      return static_cast<double>(v);
    };
    switch (type) {
      case Type::kInt8:
        return as(int8_t{});
      case Type::kUint8:
        return as(uint8_t{});
      case Type::kInt16:
        return as(int16_t{});
      case Type::kUint16:
        return as(uint16_t{});
      case Type::kInt32:
        return as(int32_t{});
      case Type::kUint32:
        return as(uint32_t{});
      case Type::kFloat32:
        return as(float{});
      case Type::kFloat64:
        return as(double{});
    }
    return 0;
  }

  absl::string_view body_;
  Encoding encoding_;
  size_t pos_ = 0;
};

// One colour component in [0, 1] from a value of `type`.
double ColorComponent(Type type, double value) {
  if (type == Type::kUint8 || type == Type::kInt8) value /= 255.0;
  if (type == Type::kUint16 || type == Type::kInt16) value /= 65535.0;
  if (!std::isfinite(value)) return 0.0;
  return std::clamp(value, 0.0, 1.0);
}

// Reads one record of `element`; `slots[p]` (-1: dropped) is where property p's value
// goes in `out`.
bool ReadRecord(BodyReader& reader, const Element& element, const std::vector<int>& slots,
                double* out) {
  for (size_t p = 0; p < element.properties.size(); ++p) {
    const Property& property = element.properties[p];
    double value = 0;
    if (!property.is_list) {
      if (!reader.Next(property.type, &value)) return false;
      if (slots[p] >= 0) out[slots[p]] = ColorComponent(property.type, value);
      continue;
    }
    if (!reader.Next(property.count_type, &value) || value < 0 || value > 1e6)
      return false;
    for (int k = static_cast<int>(value); k > 0; --k) {
      if (!reader.Next(property.type, &value)) return false;
    }
  }
  return true;
}

}  // namespace

absl::StatusOr<AttributeChannel> ReadPlyColors(const std::filesystem::path& path,
                                               absl::string_view bytes) {
  const std::string file = path.filename().string();
  absl::StatusOr<Header> header = ParseHeader(bytes, file);
  if (!header.ok()) return header.status();
  BodyReader reader(bytes.substr(header->body), header->encoding);
  for (const Element& element : header->elements) {
    std::vector<int> slots(element.properties.size(), -1);
    int found = 0;
    if (element.name == "vertex") {
      for (size_t p = 0; p < element.properties.size(); ++p) {
        const std::string& name = element.properties[p].name;
        for (int c = 0; c < 3; ++c) {
          static constexpr const char* kNames[3][2] = {
              {"red", "r"}, {"green", "g"}, {"blue", "b"}};
          if (!element.properties[p].is_list &&
              (name == kNames[c][0] || name == kNames[c][1] ||
               name == absl::StrCat("diffuse_", kNames[c][0]))) {
            slots[p] = c;
            ++found;
          }
        }
      }
      if (found != 3) {
        return absl::InvalidArgumentError(
            absl::StrCat(file, ": its vertices have no red, green and blue properties"));
      }
    }
    AttributeChannel channel{"color", AttributeKind::kColor, 3, {}, {}};
    if (element.name == "vertex") channel.values.resize(element.count * 3);
    double ignored[3];
    for (int64_t r = 0; r < element.count; ++r) {
      double* out = element.name == "vertex" ? &channel.values[r * 3] : ignored;
      if (!ReadRecord(reader, element, slots, out)) {
        return absl::InvalidArgumentError(
            absl::StrCat(file, ": truncated or malformed ", element.name, " record ", r));
      }
    }
    if (element.name == "vertex") return channel;
  }
  return absl::InvalidArgumentError(absl::StrCat(file, ": no vertex element"));
}

}  // namespace cmaps::cli
