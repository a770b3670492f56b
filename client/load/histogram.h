// A log-bucketed latency histogram (HdrHistogram-like): exact below 128 ns, then 64
// buckets per power of two (relative error under 1.6%), so any two histograms have the
// same buckets and merge by adding counts. Not thread-safe: one per recorder.
#ifndef CMAPS_CLIENT_LOAD_HISTOGRAM_H_
#define CMAPS_CLIENT_LOAD_HISTOGRAM_H_

#include <cstdint>
#include <vector>

namespace cmaps::load {

class LogHistogram {
 public:
  LogHistogram();

  void Record(uint64_t nanoseconds);
  void Merge(const LogHistogram& other);

  uint64_t count() const { return count_; }
  uint64_t max() const { return max_; }
  double mean() const { return count_ == 0 ? 0.0 : sum_ / static_cast<double>(count_); }
  // The value at quantile q in [0, 1] (the middle of its bucket; 0 when empty).
  uint64_t Quantile(double q) const;

  // Bucket layout, exposed for tests.
  static int BucketOf(uint64_t value);
  static uint64_t BucketLow(int bucket);   // smallest value of the bucket
  static uint64_t BucketHigh(int bucket);  // largest value of the bucket

 private:
  std::vector<uint64_t> counts_;
  uint64_t count_ = 0;
  uint64_t max_ = 0;
  double sum_ = 0.0;
};

}  // namespace cmaps::load

#endif  // CMAPS_CLIENT_LOAD_HISTOGRAM_H_
