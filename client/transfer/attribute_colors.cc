#include "transfer/attribute_colors.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace cmaps::cli {
namespace {

// Where `value` lies in [min, max], in [0, 1] (0.5 for an empty range).
double Normalized(double value, double min, double max) {
  if (!(max > min)) return 0.5;
  return std::clamp((value - min) / (max - min), 0.0, 1.0);
}

// Five stops of matplotlib's viridis, linearly interpolated.
Rgb Ramp(double t) {
  static constexpr Rgb kStops[] = {{0.267, 0.005, 0.329},
                                   {0.231, 0.322, 0.545},
                                   {0.129, 0.569, 0.549},
                                   {0.369, 0.788, 0.384},
                                   {0.992, 0.906, 0.145}};
  const double x = std::clamp(t, 0.0, 1.0) * 4.0;
  const int k = std::min(3, static_cast<int>(x));
  const double f = x - k;
  const Rgb& a = kStops[k];
  const Rgb& b = kStops[k + 1];
  return {a.r + f * (b.r - a.r), a.g + f * (b.g - a.g), a.b + f * (b.b - a.b)};
}

// Distinct hues along the golden angle, so neighbouring labels differ clearly.
Rgb LabelColor(int64_t label) {
  const double hue =
      std::fmod(std::abs(static_cast<double>(label)) * 0.618033988749895, 1.0) * 6.0;
  const int sector = static_cast<int>(hue) % 6;
  const double f = hue - std::floor(hue);
  const double v = 0.9, s = 0.75;
  const double p = v * (1 - s), q = v * (1 - s * f), t = v * (1 - s * (1 - f));
  switch (sector) {
    case 0:
      return {v, t, p};
    case 1:
      return {q, v, p};
    case 2:
      return {p, v, t};
    case 3:
      return {p, q, v};
    case 4:
      return {t, p, v};
    default:
      return {v, p, q};
  }
}

Rgb UvColor(double u, double v) {
  const bool dark =
      (static_cast<int>(std::floor(u * 8)) + static_cast<int>(std::floor(v * 8))) % 2;
  const double shade = dark ? 0.55 : 1.0;
  return {shade * (0.25 + 0.75 * u), shade * (0.25 + 0.75 * v), shade * 0.6};
}

}  // namespace

ColorScale ScaleOf(const AttributeChannel& channel) {
  ColorScale scale;
  const int c = channel.kind == AttributeKind::kLabel ? 0 : channel.components;
  scale.min.assign(c, std::numeric_limits<double>::infinity());
  scale.max.assign(c, -std::numeric_limits<double>::infinity());
  for (size_t k = 0; c > 0 && k < channel.values.size(); ++k) {
    scale.min[k % c] = std::min(scale.min[k % c], channel.values[k]);
    scale.max[k % c] = std::max(scale.max[k % c], channel.values[k]);
  }
  return scale;
}

std::vector<Rgb> AttributeColors(const AttributeChannel& channel,
                                 const ColorScale& scale) {
  const int64_t n = channel.num_vertices();
  std::vector<Rgb> colors(n);
  const int c = channel.components;
  const auto at = [&](int64_t v, int k) {
    if (k >= c || static_cast<size_t>(k) >= scale.min.size()) return 0.5;
    return Normalized(channel.values[v * c + k], scale.min[k], scale.max[k]);
  };
  for (int64_t v = 0; v < n; ++v) {
    switch (channel.kind) {
      case AttributeKind::kColor: {
        const double* rgb = &channel.values[v * 3];
        colors[v] = {std::clamp(rgb[0], 0.0, 1.0), std::clamp(rgb[1], 0.0, 1.0),
                     std::clamp(rgb[2], 0.0, 1.0)};
        break;
      }
      case AttributeKind::kUv:
        colors[v] = UvColor(at(v, 0), at(v, 1));
        break;
      case AttributeKind::kScalar:
        colors[v] = Ramp(at(v, 0));
        break;
      case AttributeKind::kVector:
        colors[v] = c == 1 ? Ramp(at(v, 0)) : Rgb{at(v, 0), at(v, 1), at(v, 2)};
        break;
      case AttributeKind::kLabel:
        colors[v] = LabelColor(channel.labels[v]);
        break;
    }
  }
  return colors;
}

}  // namespace cmaps::cli
