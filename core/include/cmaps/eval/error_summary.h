// Summary statistics of ground-truth errors (normalised geodesic errors, see
// map_evaluation.h), as the field reports them: the cumulative curve on [0, 0.25]
// (fraction of ground-truth pairs with error <= e), the mean, and the fractions under
// 0.05, 0.10 and 0.25. Errors from many shape pairs are merged exactly through a
// fixed histogram, so the summary of a whole benchmark needs no list of all errors.
#ifndef CMAPS_EVAL_ERROR_SUMMARY_H_
#define CMAPS_EVAL_ERROR_SUMMARY_H_

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace cmaps {

inline constexpr double kCurveMaxError = 0.25;  // right end of the cumulative curve
inline constexpr int kCurveSteps = 100;         // the curve has kCurveSteps + 1 points

// Threshold i of the curve, kCurveMaxError * i / kCurveSteps; exactly 0.05, 0.10 and
// 0.25 at i = 20, 40, 100.
double CurveThreshold(int i);

struct ErrorSummary {
  int64_t count = 0;         // ground-truth pairs, unmapped ones included
  int64_t num_infinite = 0;  // unmapped or unreachable (error +inf or NaN): failures
                             // at every threshold, left out of `mean`
  double mean = 0.0;         // mean of the finite errors (0 when there are none)
  double max_finite = 0.0;   // largest finite error
  double fraction_under_005 = 0.0;  // fraction of `count` with error <= 0.05
  double fraction_under_010 = 0.0;  // ... <= 0.10
  double fraction_under_025 = 0.0;  // ... <= 0.25
  std::vector<double> thresholds;   // kCurveSteps + 1 values, 0 to kCurveMaxError
  std::vector<double> cumulative;   // same size: fraction of `count` with error <=
                                    // thresholds[i]; non-decreasing

  // One line, e.g. "5000 pairs: mean 0.0412, <=0.05 71.2%, <=0.10 90.3%, <=0.25 99.1%".
  std::string BriefReport() const;
};

// Accumulates errors of many maps; Merge() combines accumulators of different pairs
// (or threads) exactly: the curve points are histogram counts and the mean is a sum.
// Negative errors count as 0; NaN counts as +inf (a failure).
class ErrorAccumulator {
 public:
  ErrorAccumulator();

  void Add(double error);
  void Add(std::span<const double> errors);
  void Merge(const ErrorAccumulator& other);

  int64_t count() const { return count_; }
  ErrorSummary Summary() const;

 private:
  // counts_[i]: errors e with CurveThreshold(i - 1) < e <= CurveThreshold(i)
  // (counts_[0]: e <= 0); errors above kCurveMaxError only enter count_ and the sums.
  std::vector<int64_t> counts_;
  int64_t count_ = 0;
  int64_t num_infinite_ = 0;
  double finite_sum_ = 0.0;
  double max_finite_ = 0.0;
};

// Summary of one list of errors.
ErrorSummary SummarizeErrors(std::span<const double> errors);

}  // namespace cmaps

#endif  // CMAPS_EVAL_ERROR_SUMMARY_H_
