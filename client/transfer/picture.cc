#include "transfer/picture.h"

#include <algorithm>
#include <cmath>

#include "absl/strings/ascii.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_replace.h"
#include "cmaps/base/atomic_file.h"
#include "transfer/mesh_view.h"
#include "transfer/png_writer.h"

namespace cmaps::cli {
namespace {

constexpr double kTitleHeight = 40;
constexpr double kMargin = 12;

// Where panel p's mesh goes, at `scale` pixels per picture pixel.
Box PanelBox(int p, double scale) {
  return {scale * (p * kPanelWidth + kMargin), scale * (kTitleHeight + kMargin),
          scale * (kPanelWidth - 2 * kMargin),
          scale * (kPanelHeight - kTitleHeight - 2 * kMargin)};
}

std::string Hex(const Rgb& c) {
  const auto byte = [](double v) {
    return static_cast<int>(std::lround(std::clamp(v, 0.0, 1.0) * 255));
  };
  return absl::StrFormat("#%02x%02x%02x", byte(c.r), byte(c.g), byte(c.b));
}

std::string EscapeXml(absl::string_view text) {
  return absl::StrReplaceAll(text, {{"&", "&amp;"}, {"<", "&lt;"}, {">", "&gt;"}});
}

// Fills one triangle into `canvas` (edge functions over its bounding box).
void FillTriangle(const ScreenTriangle& t, int width, int height,
                  std::vector<unsigned char>& canvas) {
  const double area =
      (t.x[1] - t.x[0]) * (t.y[2] - t.y[0]) - (t.x[2] - t.x[0]) * (t.y[1] - t.y[0]);
  if (area == 0) return;
  const int x0 =
      std::max(0, static_cast<int>(std::floor(*std::min_element(t.x, t.x + 3))));
  const int x1 =
      std::min(width - 1, static_cast<int>(std::ceil(*std::max_element(t.x, t.x + 3))));
  const int y0 =
      std::max(0, static_cast<int>(std::floor(*std::min_element(t.y, t.y + 3))));
  const int y1 =
      std::min(height - 1, static_cast<int>(std::ceil(*std::max_element(t.y, t.y + 3))));
  const unsigned char rgb[3] = {
      static_cast<unsigned char>(std::lround(std::clamp(t.color.r, 0.0, 1.0) * 255)),
      static_cast<unsigned char>(std::lround(std::clamp(t.color.g, 0.0, 1.0) * 255)),
      static_cast<unsigned char>(std::lround(std::clamp(t.color.b, 0.0, 1.0) * 255))};
  const double sign = area > 0 ? 1 : -1;
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) {
      const double px = x + 0.5, py = y + 0.5;
      bool inside = true;
      for (int k = 0; k < 3 && inside; ++k) {
        const int a = k, b = (k + 1) % 3;
        const double edge =
            (t.x[b] - t.x[a]) * (py - t.y[a]) - (t.y[b] - t.y[a]) * (px - t.x[a]);
        inside = sign * edge >= 0;
      }
      if (inside)
        std::copy(rgb, rgb + 3, &canvas[(static_cast<size_t>(y) * width + x) * 3]);
    }
  }
}

}  // namespace

std::string SvgPicture(std::span<const PicturePanel> panels) {
  const int width = kPanelWidth * static_cast<int>(panels.size());
  std::string svg = absl::StrFormat(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%d\" height=\"%d\" "
      "viewBox=\"0 0 %d %d\">\n<rect width=\"100%%\" height=\"100%%\" fill=\"white\"/>\n",
      width, kPanelHeight, width, kPanelHeight);
  for (size_t p = 0; p < panels.size(); ++p) {
    absl::StrAppendFormat(&svg,
                          "<text x=\"%d\" y=\"28\" font-family=\"sans-serif\" "
                          "font-size=\"18\" text-anchor=\"middle\">%s</text>\n",
                          static_cast<int>(p) * kPanelWidth + kPanelWidth / 2,
                          EscapeXml(panels[p].title));
    absl::StrAppend(&svg, "<g stroke-width=\"0.6\" stroke-linejoin=\"round\">\n");
    for (const ScreenTriangle& t :
         ViewMesh(*panels[p].mesh, panels[p].colors, PanelBox(static_cast<int>(p), 1))) {
      const std::string color = Hex(t.color);
      // The stroke in the fill colour hides the hairline gaps anti-aliasing leaves.
      absl::StrAppendFormat(&svg,
                            "<polygon points=\"%.1f,%.1f %.1f,%.1f %.1f,%.1f\" "
                            "fill=\"%s\" stroke=\"%s\"/>\n",
                            t.x[0], t.y[0], t.x[1], t.y[1], t.x[2], t.y[2], color, color);
    }
    absl::StrAppend(&svg, "</g>\n");
  }
  absl::StrAppend(&svg, "</svg>\n");
  return svg;
}

std::vector<unsigned char> RasterPicture(std::span<const PicturePanel> panels, int* width,
                                         int* height) {
  constexpr int kSuper = 2;
  *width = kPanelWidth * static_cast<int>(panels.size());
  *height = kPanelHeight;
  const int big_width = *width * kSuper, big_height = *height * kSuper;
  std::vector<unsigned char> big(static_cast<size_t>(big_width) * big_height * 3, 255);
  for (size_t p = 0; p < panels.size(); ++p) {
    for (const ScreenTriangle& t : ViewMesh(*panels[p].mesh, panels[p].colors,
                                            PanelBox(static_cast<int>(p), kSuper))) {
      FillTriangle(t, big_width, big_height, big);
    }
  }
  std::vector<unsigned char> rgb(static_cast<size_t>(*width) * *height * 3);
  for (int y = 0; y < *height; ++y) {
    for (int x = 0; x < *width; ++x) {
      for (int c = 0; c < 3; ++c) {
        int sum = 0;
        for (int dy = 0; dy < kSuper; ++dy) {
          for (int dx = 0; dx < kSuper; ++dx) {
            sum += big[((static_cast<size_t>(y) * kSuper + dy) * big_width + x * kSuper +
                        dx) *
                           3 +
                       c];
          }
        }
        rgb[(static_cast<size_t>(y) * *width + x) * 3 + c] =
            static_cast<unsigned char>(sum / (kSuper * kSuper));
      }
    }
  }
  return rgb;
}

absl::Status WritePicture(const std::filesystem::path& path,
                          std::span<const PicturePanel> panels) {
  const std::string extension = absl::AsciiStrToLower(path.extension().string());
  if (extension == ".svg") return WriteFileAtomically(path, SvgPicture(panels));
  if (extension != ".png") {
    return absl::InvalidArgumentError(
        absl::StrCat("--picture ", path.string(), ": must end in .svg or .png"));
  }
  int width = 0, height = 0;
  const std::vector<unsigned char> rgb = RasterPicture(panels, &width, &height);
  absl::StatusOr<std::string> png = EncodePng(rgb, width, height);
  if (!png.ok()) return png.status();
  return WriteFileAtomically(path, *png);
}

}  // namespace cmaps::cli
