#include "mesh/internal/ply_body.h"

#include <algorithm>
#include <bit>
#include <cstring>
#include <string>
#include <utility>
#include <vector>

#include "absl/strings/str_cat.h"
#include "cmaps/base/status_macros.h"
#include "mesh/internal/mesh_builder.h"
#include "mesh/internal/text_scanner.h"

namespace cmaps::mesh_internal {
namespace {

// Values from an ascii body: one token each, across lines.
class AsciiSource {
 public:
  AsciiSource(absl::string_view body, int first_line)
      : scanner_(body), first_line_(first_line) {}

  bool ReadDouble(PlyType, double* value) {
    const absl::string_view t = Next();
    if (t.empty()) return false;
    if (!ParseDouble(t, value)) return Fail(t, "a number");
    return true;
  }
  bool ReadInt(PlyType, int64_t* value) {
    const absl::string_view t = Next();
    if (t.empty()) return false;
    if (!ParseInt64(t, value)) return Fail(t, "an integer");
    return true;
  }
  bool CanHoldList(int64_t, PlyType) { return true; }  // items are read one at a time
  bool Skip(PlyType, int64_t count) {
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

  bool ReadDouble(PlyType type, double* value) {
    unsigned char raw[8];
    if (!Load(type, raw)) return false;
    switch (type) {
      case PlyType::kFloat32: {
        float f;
        std::memcpy(&f, raw, 4);
        *value = f;
        return true;
      }
      case PlyType::kFloat64:
        std::memcpy(value, raw, 8);
        return true;
      default:
        *value = static_cast<double>(AsInteger(type, raw));
        return true;
    }
  }
  bool ReadInt(PlyType type, int64_t* value) {
    unsigned char raw[8];
    if (!Load(type, raw)) return false;
    *value = AsInteger(type, raw);
    return true;
  }
  // A list of `count` items fits in what is left (checked before reading any).
  bool CanHoldList(int64_t count, PlyType type) {
    return count >= 0 && count <= remaining() / SizeOf(type);
  }
  bool Skip(PlyType type, int64_t count) {
    if (!CanHoldList(count, type)) return false;
    pos_ += static_cast<size_t>(count * SizeOf(type));
    return true;
  }
  bool AtEnd() const { return pos_ == body_.size(); }
  int64_t remaining() const { return static_cast<int64_t>(body_.size() - pos_); }
  const std::string& error() const { return error_; }  // always empty: only truncation

 private:
  bool Load(PlyType type, unsigned char* raw) {
    const int size = SizeOf(type);
    if (remaining() < size) return false;
    std::memcpy(raw, body_.data() + pos_, size);
    if (swap_) std::reverse(raw, raw + size);
    pos_ += size;
    return true;
  }
  static int64_t AsInteger(PlyType type, const unsigned char* raw) {
    switch (type) {
      case PlyType::kInt8:
        return static_cast<int8_t>(raw[0]);
      case PlyType::kUint8:
        return raw[0];
      case PlyType::kInt16:
        return Copy<int16_t>(raw);
      case PlyType::kUint16:
        return Copy<uint16_t>(raw);
      case PlyType::kInt32:
        return Copy<int32_t>(raw);
      case PlyType::kUint32:
        return Copy<uint32_t>(raw);
      default:
        return 0;  // float types never reach here (lists of integers only)
    }
  }
  template <typename T>
  static T Copy(const unsigned char* raw) {
    T v;
    std::memcpy(&v, raw, sizeof v);
    return v;
  }

  absl::string_view body_;
  size_t pos_ = 0;
  bool swap_;
  std::string error_;
};

// The records of one element, read from a Source into reused buffers.
template <typename Source>
class RecordReader {
 public:
  RecordReader(Source* source, const PlyElement& element, std::vector<PlyUse> uses)
      : source_(source),
        element_(element),
        uses_(std::move(uses)),
        scalars_(element.properties.size(), 0.0) {}

  absl::Status Read(int64_t index, PlyRecord* record) {
    for (size_t p = 0; p < element_.properties.size(); ++p) {
      const PlyHeaderProperty& property = element_.properties[p];
      if (property.is_list) {
        CMAPS_RETURN_IF_ERROR(ReadList(property, uses_[p] == PlyUse::kList, index));
      } else if (uses_[p] == PlyUse::kScalar) {
        if (!source_->ReadDouble(property.type, &scalars_[p])) return Failure(index);
      } else if (!source_->Skip(property.type, 1)) {
        return Failure(index);
      }
    }
    *record = {scalars_, list_};
    return absl::OkStatus();
  }

 private:
  absl::Status ReadList(const PlyHeaderProperty& property, bool take, int64_t index) {
    int64_t count = 0;
    if (!source_->ReadInt(property.count_type, &count)) return Failure(index);
    if (count < 0) {
      return absl::InvalidArgumentError(
          absl::StrCat(element_.name, " ", index, ": negative list size ", count));
    }
    if (!source_->CanHoldList(count, property.type)) {
      return absl::InvalidArgumentError(
          absl::StrCat("truncated: ", element_.name, " ", index, " of ", element_.count,
                       " declares a list of ", count, " items but only ",
                       source_->remaining(), " bytes remain"));
    }
    if (!take)
      return source_->Skip(property.type, count) ? absl::OkStatus() : Failure(index);
    list_.clear();  // filled item by item: never sized from `count`
    for (int64_t k = 0; k < count; ++k) {
      int64_t item = 0;
      if (!source_->ReadInt(property.type, &item)) return Failure(index);
      list_.push_back(item);
    }
    return absl::OkStatus();
  }

  // Why record `index` could not be read: the source's reason, or the end of the data.
  absl::Status Failure(int64_t index) const {
    if (!source_->error().empty()) {
      return absl::InvalidArgumentError(
          absl::StrCat(element_.name, " ", index, ": ", source_->error()));
    }
    return absl::InvalidArgumentError(absl::StrCat("truncated: the file ends in ",
                                                   element_.name, " ", index, " of ",
                                                   element_.count));
  }

  Source* source_;
  const PlyElement& element_;
  const std::vector<PlyUse> uses_;
  std::vector<double> scalars_;  // by property index
  std::vector<int64_t> list_;
};

template <typename Source>
absl::Status ReadElements(const PlyHeader& header, Source* source, PlyRecordSink* sink) {
  for (int e = 0; e < static_cast<int>(header.elements.size()); ++e) {
    const PlyElement& element = header.elements[e];
    if (element.properties.empty()) continue;  // no data at all, whatever the count
    std::vector<PlyUse> uses(element.properties.size());
    for (int p = 0; p < static_cast<int>(uses.size()); ++p) uses[p] = sink->Use(e, p);
    RecordReader<Source> reader(source, element, std::move(uses));
    for (int64_t i = 0; i < element.count; ++i) {
      PlyRecord record;
      CMAPS_RETURN_IF_ERROR(reader.Read(i, &record));
      CMAPS_RETURN_IF_ERROR(sink->Take(e, i, record));
    }
  }
  if (!source->AtEnd()) {
    return absl::InvalidArgumentError("unexpected data after the last element");
  }
  return absl::OkStatus();
}

// The fewest bytes a record of `element` takes: exact sizes for binary scalars, the
// count alone for binary lists (they may be empty), "0 " per value for ascii.
int64_t MinRecordBytes(const PlyElement& element, PlyEncoding encoding) {
  int64_t bytes = 0;
  for (const PlyHeaderProperty& p : element.properties) {
    if (encoding == PlyEncoding::kAscii) {
      bytes += 2;
    } else {
      bytes += SizeOf(p.is_list ? p.count_type : p.type);
    }
  }
  return bytes;
}

}  // namespace

absl::Status CheckPlyBody(const PlyHeader& header, absl::string_view data) {
  const absl::string_view body = data.substr(header.body_offset);
  const bool ascii = header.encoding == PlyEncoding::kAscii;
  size_t nul = 0;
  if (ascii && FindNul(body, &nul)) {
    return absl::InvalidArgumentError(absl::StrCat(
        "NUL byte at offset ", header.body_offset + nul, " in an ascii PLY body"));
  }
  std::vector<std::string> names;  // DeclaredRecords holds views into these
  names.reserve(header.elements.size());
  std::vector<DeclaredRecords> declared;
  for (const PlyElement& element : header.elements) {
    names.push_back(element.name == "vertex" ? "vertices"
                    : element.name == "face"
                        ? "faces"
                        : absl::StrCat("\"", element.name, "\" records"));
    declared.push_back(
        {names.back(), element.count, MinRecordBytes(element, header.encoding)});
  }
  // +1 for ascii: the last value may lack its separator.
  return CheckDeclaredCounts(declared,
                             static_cast<int64_t>(body.size()) + (ascii ? 1 : 0));
}

absl::Status ReadPlyBody(const PlyHeader& header, absl::string_view data,
                         PlyRecordSink* sink) {
  const absl::string_view body = data.substr(header.body_offset);
  if (header.encoding == PlyEncoding::kAscii) {
    AsciiSource source(body, header.body_line);
    return ReadElements(header, &source, sink);
  }
  BinarySource source(body, header.encoding == PlyEncoding::kBigEndian);
  return ReadElements(header, &source, sink);
}

}  // namespace cmaps::mesh_internal
