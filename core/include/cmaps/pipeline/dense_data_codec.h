// Encoding of a collection's dense-map data (initial/dense_shape_data.h) as the
// snapshot section DENS, so that dense vertex maps of a loaded snapshot need no
// eigensolve (docs/SNAPSHOT.md).
//
// Layout (little endian, ByteWriter): magic "CMDD", u32 version (1), u32 n (the
// collection's shape count), then per shape: u8 present (0 or 1), and when present:
// u32 #Vc, u32 K, #Vc x i32 component vertices, #Vc * K x f32 basis (column-major),
// u32 #points, #points x i32 ZoomOut points, M_i x i32 local sample ids (M_i, the
// shape's sample count, implied). Every count is checked against the shape and against
// the bytes left before anything is allocated from it.
#ifndef CMAPS_PIPELINE_DENSE_DATA_CODEC_H_
#define CMAPS_PIPELINE_DENSE_DATA_CODEC_H_

#include <span>
#include <string>
#include <string_view>

#include "absl/status/statusor.h"
#include "cmaps/initial/dense_shape_data.h"
#include "cmaps/shape/shape.h"

namespace cmaps {

inline constexpr char kDenseDataSectionTag[] = "DENS";
inline constexpr uint32_t kDenseDataVersion = 1;

std::string EncodeDenseData(const CollectionDenseData& data);

// DataLoss on truncated or malformed bytes (a wrong magic, an unknown version, a
// count that does not fit, non-finite values, ids out of range: each shape's data is
// checked by DenseShapeData::Validate against `shapes`), and when the shape count is
// not that of `shapes`. Never crashes on corrupt input.
absl::StatusOr<CollectionDenseData> DecodeDenseData(std::string_view bytes,
                                                    std::span<const Shape> shapes);

}  // namespace cmaps

#endif  // CMAPS_PIPELINE_DENSE_DATA_CODEC_H_
