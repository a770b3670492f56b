// Cumulative error curves drawn as a standalone SVG file (no external tools): x is
// the normalised geodesic error in [0, max_error], y the percentage of ground-truth
// correspondences with at most that error, one labelled polyline per method.
#ifndef CMAPS_EVAL_CURVE_PLOT_H_
#define CMAPS_EVAL_CURVE_PLOT_H_

#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "cmaps/eval/error_summary.h"

namespace cmaps {

struct CurveSeries {
  std::string label;               // legend text (escaped when written)
  std::vector<double> thresholds;  // increasing errors, e.g. ErrorSummary::thresholds
  std::vector<double> fractions;   // same size, in [0, 1]
};

// The curve of `summary` under `label`.
CurveSeries CurveFromSummary(std::string label, const ErrorSummary& summary);

struct CurvePlotOptions {
  int width = 640;                    // pixels, 200..10000
  int height = 480;                   // pixels, 200..10000
  double max_error = kCurveMaxError;  // right end of the x axis (> 0)
  std::string title;                  // drawn above the plot when not empty
  absl::Status Validate() const;
};

// The SVG document. Fails (InvalidArgument) on invalid options, a series whose two
// vectors differ in size, are empty, or hold non-finite values; points beyond
// max_error are clipped, fractions clamped to [0, 1].
absl::StatusOr<std::string> RenderCurvesSvg(std::span<const CurveSeries> series,
                                            const CurvePlotOptions& options = {});

// RenderCurvesSvg written to `path` (temporary file and rename).
absl::Status WriteCurvesSvg(const std::filesystem::path& path,
                            std::span<const CurveSeries> series,
                            const CurvePlotOptions& options = {});

}  // namespace cmaps

#endif  // CMAPS_EVAL_CURVE_PLOT_H_
