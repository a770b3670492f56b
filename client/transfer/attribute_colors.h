// Per-vertex display colours of an attribute, for the transfer picture and the PLY
// output: colours as they are, UVs as a checkerboard tinted by (u, v) (so a person sees
// how the texture lands), scalars on a viridis-like ramp, vectors as RGB of their first
// three components, labels from a fixed palette. Real values are normalised by the
// ranges of the source, so that source and target share one colour scale.
#ifndef CMAPS_CLIENT_TRANSFER_ATTRIBUTE_COLORS_H_
#define CMAPS_CLIENT_TRANSFER_ATTRIBUTE_COLORS_H_

#include <vector>

#include "cmaps/transfer/attributes.h"

namespace cmaps::cli {

struct Rgb {
  double r = 0, g = 0, b = 0;  // each in [0, 1]
};

// Per component: the range that maps to the ends of the colour scale.
struct ColorScale {
  std::vector<double> min, max;
};

ColorScale ScaleOf(const AttributeChannel& channel);

// One colour per vertex of `channel`.
std::vector<Rgb> AttributeColors(const AttributeChannel& channel,
                                 const ColorScale& scale);

}  // namespace cmaps::cli

#endif  // CMAPS_CLIENT_TRANSFER_ATTRIBUTE_COLORS_H_
