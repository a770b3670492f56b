#include "histogram.h"

#include <algorithm>
#include <bit>
#include <cmath>

namespace cmaps::load {
namespace {

constexpr int kSubBits = 6;                   // 64 buckets per power of two
constexpr uint64_t kExact = 2u << kSubBits;   // values below are their own bucket
constexpr int kFirstExponent = kSubBits + 1;  // bit_width(kExact) - 1
constexpr int kBuckets = kExact + (64 - kFirstExponent) * (1 << kSubBits);

}  // namespace

LogHistogram::LogHistogram() : counts_(kBuckets, 0) {}

int LogHistogram::BucketOf(uint64_t value) {
  if (value < kExact) return static_cast<int>(value);
  const int exponent = std::bit_width(value) - 1;
  const int sub =
      static_cast<int>((value >> (exponent - kSubBits)) & ((1 << kSubBits) - 1));
  return static_cast<int>(kExact) + (exponent - kFirstExponent) * (1 << kSubBits) + sub;
}

uint64_t LogHistogram::BucketLow(int bucket) {
  if (bucket < static_cast<int>(kExact)) return static_cast<uint64_t>(bucket);
  const int above = bucket - static_cast<int>(kExact);
  const int exponent = kFirstExponent + above / (1 << kSubBits);
  const uint64_t sub = above % (1 << kSubBits);
  return (uint64_t{1} << exponent) + (sub << (exponent - kSubBits));
}

uint64_t LogHistogram::BucketHigh(int bucket) {
  if (bucket + 1 >= kBuckets) return UINT64_MAX;
  return BucketLow(bucket + 1) - 1;
}

void LogHistogram::Record(uint64_t nanoseconds) {
  ++counts_[BucketOf(nanoseconds)];
  ++count_;
  max_ = std::max(max_, nanoseconds);
  sum_ += static_cast<double>(nanoseconds);
}

void LogHistogram::Merge(const LogHistogram& other) {
  for (int b = 0; b < kBuckets; ++b) counts_[b] += other.counts_[b];
  count_ += other.count_;
  max_ = std::max(max_, other.max_);
  sum_ += other.sum_;
}

uint64_t LogHistogram::Quantile(double q) const {
  if (count_ == 0) return 0;
  const uint64_t rank = std::max<uint64_t>(
      1, static_cast<uint64_t>(std::ceil(std::clamp(q, 0.0, 1.0) * count_)));
  uint64_t seen = 0;
  for (int b = 0; b < kBuckets; ++b) {
    seen += counts_[b];
    if (seen >= rank) {
      const uint64_t low = BucketLow(b), high = BucketHigh(b);
      return std::min(max_, low + (high - low) / 2);
    }
  }
  return max_;
}

}  // namespace cmaps::load
