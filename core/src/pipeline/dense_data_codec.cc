// The DENS snapshot section (see dense_data_codec.h).
#include "cmaps/pipeline/dense_data_codec.h"

#include <cstdint>
#include <vector>

#include "absl/strings/str_cat.h"
#include "cmaps/base/status_macros.h"
#include "cmaps/store/byte_io.h"

namespace cmaps {
namespace {

constexpr char kMagic[4] = {'C', 'M', 'D', 'D'};
constexpr uint32_t kMaxBasisSize = 2000;  // EigenOptions::num_eigenpairs' bound

absl::Status Corrupt(const std::string& what) {
  return absl::DataLossError(absl::StrCat("dense-map data section: ", what));
}

void PutInts(ByteWriter& out, const std::vector<int>& values) {
  for (const int v : values) out.Put<int32_t>(v);
}

absl::Status GetInts(ByteReader& in, uint64_t count, std::vector<int>* out) {
  std::vector<int32_t> raw;
  CMAPS_RETURN_IF_ERROR(in.GetArray(count, &raw));
  out->assign(raw.begin(), raw.end());
  return absl::OkStatus();
}

absl::StatusOr<DenseShapeData> DecodeShape(ByteReader& in, const Shape& shape) {
  DenseShapeData data;
  CMAPS_ASSIGN_OR_RETURN(const uint32_t nc, in.Get<uint32_t>());
  CMAPS_ASSIGN_OR_RETURN(const uint32_t k, in.Get<uint32_t>());
  if (nc > static_cast<uint32_t>(shape.mesh.num_vertices()) || k > kMaxBasisSize) {
    return Corrupt(absl::StrCat(shape.name, ": sizes ", nc, " x ", k, " do not fit"));
  }
  CMAPS_RETURN_IF_ERROR(GetInts(in, nc, &data.component_vertices));
  std::vector<float> basis;
  CMAPS_RETURN_IF_ERROR(in.GetArray(static_cast<uint64_t>(nc) * k, &basis));
  data.basis = Eigen::Map<const Eigen::MatrixXf>(basis.data(), nc, k);
  CMAPS_ASSIGN_OR_RETURN(const uint32_t num_points, in.Get<uint32_t>());
  if (num_points > nc) return Corrupt(absl::StrCat(shape.name, ": point count"));
  CMAPS_RETURN_IF_ERROR(GetInts(in, num_points, &data.points));
  CMAPS_RETURN_IF_ERROR(GetInts(in, shape.num_samples(), &data.sample_local));
  const absl::Status valid =
      data.Validate(shape.mesh.num_vertices(), shape.num_samples());
  if (!valid.ok()) return Corrupt(absl::StrCat(shape.name, ": ", valid.message()));
  return data;
}

}  // namespace

std::string EncodeDenseData(const CollectionDenseData& data) {
  ByteWriter out;
  for (const char c : kMagic) out.Put<char>(c);
  out.Put<uint32_t>(kDenseDataVersion);
  out.Put<uint32_t>(static_cast<uint32_t>(data.shapes.size()));
  for (const std::optional<DenseShapeData>& shape : data.shapes) {
    out.Put<uint8_t>(shape ? 1 : 0);
    if (!shape) continue;
    out.Put<uint32_t>(shape->num_vertices());
    out.Put<uint32_t>(shape->size());
    PutInts(out, shape->component_vertices);
    out.PutArray(shape->basis.data(), static_cast<size_t>(shape->basis.size()));
    out.Put<uint32_t>(static_cast<uint32_t>(shape->points.size()));
    PutInts(out, shape->points);
    PutInts(out, shape->sample_local);
  }
  return out.Release();
}

absl::StatusOr<CollectionDenseData> DecodeDenseData(std::string_view bytes,
                                                    std::span<const Shape> shapes) {
  ByteReader in(bytes);
  for (const char c : kMagic) {
    CMAPS_ASSIGN_OR_RETURN(const char got, in.Get<char>());
    if (got != c) return Corrupt("bad magic");
  }
  CMAPS_ASSIGN_OR_RETURN(const uint32_t version, in.Get<uint32_t>());
  if (version != kDenseDataVersion) {
    return Corrupt(absl::StrCat("unknown version ", version));
  }
  CMAPS_ASSIGN_OR_RETURN(const uint32_t n, in.Get<uint32_t>());
  if (n != shapes.size()) {
    return Corrupt(absl::StrCat(n, " shapes, the snapshot has ", shapes.size()));
  }
  CollectionDenseData data;
  data.shapes.resize(n);
  for (uint32_t s = 0; s < n; ++s) {
    CMAPS_ASSIGN_OR_RETURN(const uint8_t present, in.Get<uint8_t>());
    if (present > 1) return Corrupt(absl::StrCat("shape ", s, ": bad presence flag"));
    if (present == 0) continue;
    CMAPS_ASSIGN_OR_RETURN(data.shapes[s], DecodeShape(in, shapes[s]));
  }
  if (in.remaining() != 0) return Corrupt("trailing bytes");
  return data;
}

}  // namespace cmaps
