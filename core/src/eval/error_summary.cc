// Cumulative error curves and their summary figures, through an exact histogram.
#include "cmaps/eval/error_summary.h"

#include <algorithm>
#include <cmath>

#include "absl/strings/str_format.h"

namespace cmaps {

static_assert(kCurveSteps % 20 == 0, "0.05 and 0.10 must be curve thresholds");

double CurveThreshold(int i) { return (kCurveMaxError * i) / kCurveSteps; }

ErrorAccumulator::ErrorAccumulator() : counts_(kCurveSteps + 1, 0) {}

void ErrorAccumulator::Add(double error) {
  ++count_;
  if (std::isnan(error) || std::isinf(error)) {
    ++num_infinite_;
    return;
  }
  error = std::max(error, 0.0);
  finite_sum_ += error;
  max_finite_ = std::max(max_finite_, error);
  if (error > kCurveMaxError) return;
  // The smallest i with error <= CurveThreshold(i): a first guess, corrected so that
  // the comparison with the very thresholds of the curve decides.
  int i = static_cast<int>(std::ceil(error / kCurveMaxError * kCurveSteps));
  i = std::clamp(i, 0, kCurveSteps);
  while (i > 0 && error <= CurveThreshold(i - 1)) --i;
  while (i < kCurveSteps && error > CurveThreshold(i)) ++i;
  ++counts_[i];
}

void ErrorAccumulator::Add(std::span<const double> errors) {
  for (const double error : errors) Add(error);
}

void ErrorAccumulator::Merge(const ErrorAccumulator& other) {
  for (int i = 0; i <= kCurveSteps; ++i) counts_[i] += other.counts_[i];
  count_ += other.count_;
  num_infinite_ += other.num_infinite_;
  finite_sum_ += other.finite_sum_;
  max_finite_ = std::max(max_finite_, other.max_finite_);
}

ErrorSummary ErrorAccumulator::Summary() const {
  ErrorSummary summary;
  summary.count = count_;
  summary.num_infinite = num_infinite_;
  const int64_t num_finite = count_ - num_infinite_;
  summary.mean = num_finite > 0 ? finite_sum_ / num_finite : 0.0;
  summary.max_finite = max_finite_;
  summary.thresholds.resize(kCurveSteps + 1);
  summary.cumulative.resize(kCurveSteps + 1);
  int64_t running = 0;
  for (int i = 0; i <= kCurveSteps; ++i) {
    running += counts_[i];
    summary.thresholds[i] = CurveThreshold(i);
    summary.cumulative[i] = count_ > 0 ? static_cast<double>(running) / count_ : 0.0;
  }
  summary.fraction_under_005 = summary.cumulative[kCurveSteps / 5];
  summary.fraction_under_010 = summary.cumulative[2 * kCurveSteps / 5];
  summary.fraction_under_025 = summary.cumulative[kCurveSteps];
  return summary;
}

ErrorSummary SummarizeErrors(std::span<const double> errors) {
  ErrorAccumulator accumulator;
  accumulator.Add(errors);
  return accumulator.Summary();
}

std::string ErrorSummary::BriefReport() const {
  std::string report = absl::StrFormat(
      "%d pairs: mean %.4f, <=0.05 %.1f%%, <=0.10 %.1f%%, <=0.25 %.1f%%", count, mean,
      100.0 * fraction_under_005, 100.0 * fraction_under_010, 100.0 * fraction_under_025);
  if (num_infinite > 0) {
    absl::StrAppendFormat(&report,
                          " (%d unmapped or unreachable, counted as failures, "
                          "not in the mean)",
                          num_infinite);
  }
  return report;
}

}  // namespace cmaps
