// Encoding of one shape's matcher data (initial/shape_spectrum.h) for the work directory
// of a staged build (pipeline/build_stages.h): the "spectra" stage writes it per shape,
// the sharded "initial_maps" stage reads the two spectra of every pair it matches, so
// no eigensolve is repeated per pair or per shard.
//
// Layout (little endian, ByteWriter): magic "CMSP", u32 version (1), then the
// Laplacian (component vertices, vertex -> component, faces, vertices, stiffness in
// compressed-column form, mass, area, its summary counts), the basis (eigenvalues,
// eigenvectors, seconds, converged count), the descriptors and their coefficients, the
// multiplication and orientation operators, the ZoomOut points and the samples' local
// ids. Every value is written as it is in memory (f64 as f64), so a decoded spectrum
// gives the matcher the very same numbers as the one computed.
#ifndef CMAPS_PIPELINE_SPECTRUM_CODEC_H_
#define CMAPS_PIPELINE_SPECTRUM_CODEC_H_

#include <string>
#include <string_view>

#include "absl/status/statusor.h"
#include "cmaps/initial/shape_spectrum.h"
#include "cmaps/shape/shape.h"

namespace cmaps {

inline constexpr uint32_t kSpectrumCodecVersion = 1;

std::string EncodeShapeSpectrum(const ShapeSpectrum& spectrum);

// DataLoss on truncated or malformed bytes: a wrong magic or version, sizes that do not
// agree with each other or with `shape` (its vertex and sample counts), ids out of
// range, non-finite values. Never crashes on corrupt input.
absl::StatusOr<ShapeSpectrum> DecodeShapeSpectrum(std::string_view bytes,
                                                  const Shape& shape);

}  // namespace cmaps

#endif  // CMAPS_PIPELINE_SPECTRUM_CODEC_H_
