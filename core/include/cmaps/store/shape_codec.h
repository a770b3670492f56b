// Encoding of preprocessed shapes (mesh, samples, distances) as a snapshot section.
#ifndef CMAPS_STORE_SHAPE_CODEC_H_
#define CMAPS_STORE_SHAPE_CODEC_H_

#include <span>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "cmaps/shape/shape.h"

namespace cmaps {

inline constexpr char kShapesSectionTag[] = "SHPS";

std::string EncodeShapes(std::span<const Shape> shapes);

// Validates everything it reads: counts against the bytes left, vertex and sample ids
// against their ranges, finite non-negative distances forming a symmetric matrix with a
// zero diagonal, finite vertex coordinates.
absl::StatusOr<std::vector<Shape>> DecodeShapes(std::string_view bytes);

}  // namespace cmaps

#endif  // CMAPS_STORE_SHAPE_CODEC_H_
