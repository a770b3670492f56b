#include "scenario_stats.h"

#include "absl/strings/str_cat.h"

namespace cmaps::load {
namespace {

constexpr size_t kKeptErrors = 8;

}  // namespace

ScenarioStats::ScenarioStats(std::string name, const std::atomic<Phase>* phase)
    : phase_(phase) {
  totals_.name = std::move(name);
}

void ScenarioStats::Record(const Sample& sample) {
  const bool measuring = phase_->load(std::memory_order_relaxed) == Phase::kMeasure;
  std::lock_guard lock(mutex_);
  if (sample.status_code != 0) {
    ++totals_.errors;
    if (totals_.first_errors.size() < kKeptErrors) {
      totals_.first_errors.push_back(
          absl::StrCat("status ", sample.status_code, ": ", sample.message));
    }
  }
  if (!measuring) return;
  totals_.latency.Record(sample.latency_ns);
  ++totals_.count;
  ++totals_.status_codes[sample.status_code];
  totals_.items += sample.items;
  totals_.bytes += sample.bytes;
  measured_.fetch_add(1, std::memory_order_relaxed);
}

void ScenarioStats::Error(const std::string& message) {
  std::lock_guard lock(mutex_);
  ++totals_.errors;
  if (totals_.first_errors.size() < kKeptErrors) totals_.first_errors.push_back(message);
}

void ScenarioStats::SawVersion(uint64_t version) {
  std::lock_guard lock(mutex_);
  ++totals_.versions[version];
}

uint64_t ScenarioStats::errors() const {
  std::lock_guard lock(mutex_);
  return totals_.errors;
}

ScenarioTotals ScenarioStats::Totals() const {
  std::lock_guard lock(mutex_);
  return totals_;
}

}  // namespace cmaps::load
