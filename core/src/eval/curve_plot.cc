// SVG rendering of cumulative error curves: axes with ticks, grid, labelled series and
// a legend, written as plain text so it needs no plotting library.
#include "cmaps/eval/curve_plot.h"

#include <algorithm>
#include <cmath>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "cmaps/base/status_macros.h"
#include "eval/internal/text_file.h"

namespace cmaps {
namespace {

constexpr const char* kColors[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd",
                                   "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"};
constexpr int kNumColors = sizeof(kColors) / sizeof(kColors[0]);
constexpr const char* kDashes[] = {"", "6,3", "2,2", "8,3,2,3"};
constexpr int kNumDashes = sizeof(kDashes) / sizeof(kDashes[0]);

std::string EscapeXml(absl::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        // Control characters other than tab / newline are not allowed in XML 1.0.
        if (static_cast<unsigned char>(c) < 0x20 && c != '\t' && c != '\n') {
          out += ' ';
        } else {
          out += c;
        }
    }
  }
  return out;
}

// A "nice" tick step (1, 2, 2.5 or 5 times a power of ten) giving about 5 ticks.
double TickStep(double range) {
  const double raw = range / 5.0;
  const double power = std::pow(10.0, std::floor(std::log10(raw)));
  for (const double m : {1.0, 2.0, 2.5, 5.0, 10.0}) {
    if (m * power >= raw * 0.999) return m * power;
  }
  return 10.0 * power;
}

absl::Status CheckSeries(const CurveSeries& s, int index) {
  if (s.thresholds.size() != s.fractions.size()) {
    return absl::InvalidArgumentError(
        absl::StrCat("series ", index, " (", s.label, "): ", s.thresholds.size(),
                     " thresholds but ", s.fractions.size(), " fractions"));
  }
  if (s.thresholds.empty()) {
    return absl::InvalidArgumentError(
        absl::StrCat("series ", index, " (", s.label, ") is empty"));
  }
  for (size_t i = 0; i < s.thresholds.size(); ++i) {
    if (!std::isfinite(s.thresholds[i]) || !std::isfinite(s.fractions[i])) {
      return absl::InvalidArgumentError(absl::StrCat("series ", index, " (", s.label,
                                                     "): non-finite value at point ", i));
    }
  }
  return absl::OkStatus();
}

}  // namespace

CurveSeries CurveFromSummary(std::string label, const ErrorSummary& summary) {
  return CurveSeries{std::move(label), summary.thresholds, summary.cumulative};
}

absl::Status CurvePlotOptions::Validate() const {
  if (width < 200 || width > 10000 || height < 200 || height > 10000) {
    return absl::InvalidArgumentError(absl::StrCat(
        "plot size must be within 200..10000 pixels, got ", width, "x", height));
  }
  if (!(max_error > 0.0) || !std::isfinite(max_error)) {
    return absl::InvalidArgumentError(
        absl::StrCat("max_error must be positive and finite, got ", max_error));
  }
  return absl::OkStatus();
}

absl::StatusOr<std::string> RenderCurvesSvg(std::span<const CurveSeries> series,
                                            const CurvePlotOptions& options) {
  CMAPS_RETURN_IF_ERROR(options.Validate());
  for (size_t i = 0; i < series.size(); ++i) {
    CMAPS_RETURN_IF_ERROR(CheckSeries(series[i], static_cast<int>(i)));
  }
  const double left = 72, right = 20, bottom = 56;
  const double top = options.title.empty() ? 20 : 40;
  const double plot_w = options.width - left - right;
  const double plot_h = options.height - top - bottom;
  auto px = [&](double error) { return left + plot_w * error / options.max_error; };
  auto py = [&](double fraction) { return top + plot_h * (1.0 - fraction); };

  std::string svg = absl::StrFormat(
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%d\" height=\"%d\" "
      "viewBox=\"0 0 %d %d\" font-family=\"sans-serif\" font-size=\"12\">\n"
      "<rect x=\"0\" y=\"0\" width=\"%d\" height=\"%d\" fill=\"white\"/>\n",
      options.width, options.height, options.width, options.height, options.width,
      options.height);
  if (!options.title.empty()) {
    absl::StrAppendFormat(&svg,
                          "<text x=\"%.1f\" y=\"24\" text-anchor=\"middle\" "
                          "font-size=\"14\">%s</text>\n",
                          left + plot_w / 2, EscapeXml(options.title));
  }

  // Grid and ticks: x every "nice" step, y every 20 %.
  absl::StrAppend(&svg, "<g class=\"axes\" stroke=\"#000\" stroke-width=\"1\">\n");
  const double step = TickStep(options.max_error);
  const int num_x_ticks = static_cast<int>(std::floor(options.max_error / step + 1e-9));
  for (int i = 0; i <= num_x_ticks; ++i) {
    const double x = px(i * step);
    absl::StrAppendFormat(&svg,
                          "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" "
                          "stroke=\"#ddd\"/>\n<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" "
                          "y2=\"%.1f\"/>\n",
                          x, top, x, top + plot_h, x, top + plot_h, x, top + plot_h + 5);
    absl::StrAppendFormat(&svg,
                          "<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"middle\" "
                          "stroke=\"none\">%g</text>\n",
                          x, top + plot_h + 19, i * step);
  }
  for (int percent = 0; percent <= 100; percent += 20) {
    const double y = py(percent / 100.0);
    absl::StrAppendFormat(&svg,
                          "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" "
                          "stroke=\"#ddd\"/>\n<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" "
                          "y2=\"%.1f\"/>\n",
                          left, y, left + plot_w, y, left - 5, y, left, y);
    absl::StrAppendFormat(&svg,
                          "<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"end\" "
                          "stroke=\"none\">%d</text>\n",
                          left - 8, y + 4, percent);
  }
  absl::StrAppendFormat(&svg,
                        "<rect x=\"%.1f\" y=\"%.1f\" width=\"%.1f\" height=\"%.1f\" "
                        "fill=\"none\"/>\n</g>\n",
                        left, top, plot_w, plot_h);
  absl::StrAppendFormat(
      &svg,
      "<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"middle\">geodesic error "
      "/ sqrt(area)</text>\n",
      left + plot_w / 2, options.height - 14.0);
  absl::StrAppendFormat(&svg,
                        "<text x=\"18\" y=\"%.1f\" text-anchor=\"middle\" "
                        "transform=\"rotate(-90 18 %.1f)\">%% correspondences</text>\n",
                        top + plot_h / 2, top + plot_h / 2);

  // The series, clipped to the x range.
  for (size_t i = 0; i < series.size(); ++i) {
    const CurveSeries& s = series[i];
    const char* dash = kDashes[(i / kNumColors) % kNumDashes];
    absl::StrAppendFormat(&svg,
                          "<polyline class=\"series\" fill=\"none\" stroke=\"%s\" "
                          "stroke-width=\"2\"%s points=\"",
                          kColors[i % kNumColors],
                          *dash ? absl::StrCat(" stroke-dasharray=\"", dash, "\"") : "");
    bool first = true;
    for (size_t p = 0; p < s.thresholds.size(); ++p) {
      if (s.thresholds[p] < 0.0 || s.thresholds[p] > options.max_error * (1 + 1e-12)) {
        continue;
      }
      const double fraction = std::clamp(s.fractions[p], 0.0, 1.0);
      absl::StrAppendFormat(&svg, "%s%.2f,%.2f", first ? "" : " ", px(s.thresholds[p]),
                            py(fraction));
      first = false;
    }
    absl::StrAppendFormat(&svg, "\"><title>%s</title></polyline>\n", EscapeXml(s.label));
  }

  // Legend in the lower right corner, where cumulative curves rarely are.
  if (!series.empty()) {
    size_t longest = 0;
    for (const CurveSeries& s : series) longest = std::max(longest, s.label.size());
    const double row = 18;
    const double box_w = 40 + 7.0 * static_cast<double>(std::min<size_t>(longest, 60));
    const double box_h = row * series.size() + 8;
    const double x0 = left + plot_w - box_w - 8;
    const double y0 = top + plot_h - box_h - 8;
    absl::StrAppendFormat(
        &svg,
        "<g class=\"legend\">\n<rect x=\"%.1f\" y=\"%.1f\" width=\"%.1f\" "
        "height=\"%.1f\" fill=\"white\" fill-opacity=\"0.9\" "
        "stroke=\"#888\"/>\n",
        x0, y0, box_w, box_h);
    for (size_t i = 0; i < series.size(); ++i) {
      const double y = y0 + 4 + row * (i + 0.5);
      const char* dash = kDashes[(i / kNumColors) % kNumDashes];
      absl::StrAppendFormat(&svg,
                            "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" "
                            "stroke=\"%s\" stroke-width=\"2\"%s/>\n"
                            "<text x=\"%.1f\" y=\"%.1f\">%s</text>\n",
                            x0 + 6, y, x0 + 30, y, kColors[i % kNumColors],
                            *dash ? absl::StrCat(" stroke-dasharray=\"", dash, "\"") : "",
                            x0 + 36, y + 4, EscapeXml(series[i].label));
    }
    absl::StrAppend(&svg, "</g>\n");
  }
  absl::StrAppend(&svg, "</svg>\n");
  return svg;
}

absl::Status WriteCurvesSvg(const std::filesystem::path& path,
                            std::span<const CurveSeries> series,
                            const CurvePlotOptions& options) {
  absl::StatusOr<std::string> svg = RenderCurvesSvg(series, options);
  if (!svg.ok()) return svg.status();
  return eval_internal::WriteTextFileAtomically(path, *svg);
}

}  // namespace cmaps
