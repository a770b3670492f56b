// What one scenario measured: latencies (measured phase only), status codes, items and
// bytes, and errors (any phase: an error in the warm-up fails the run as well). One
// mutex per scenario; the gRPC callback threads record into it.
#ifndef CMAPS_CLIENT_LOAD_SCENARIO_STATS_H_
#define CMAPS_CLIENT_LOAD_SCENARIO_STATS_H_

#include <atomic>
#include <cstdint>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "histogram.h"

namespace cmaps::load {

// One answered operation (a unary call, a stream, or one request of a stream).
struct Sample {
  uint64_t latency_ns = 0;
  int status_code = 0;  // grpc::StatusCode
  int64_t items = 0;    // points, rows, vertex values, ...
  int64_t bytes = 0;    // of the answer's messages
  std::string message;  // of a failed status
};

// The run's phase, shared by every recorder.
enum class Phase { kWarmup, kMeasure, kDrain };

struct ScenarioTotals {
  std::string name;
  LogHistogram latency;
  uint64_t count = 0;
  std::map<int, uint64_t> status_codes;
  uint64_t errors = 0;  // failed statuses, wrong answers, missing chunks, mixed versions
  int64_t items = 0;
  int64_t bytes = 0;
  std::vector<std::string> first_errors;  // a few, for the report
  std::map<uint64_t, uint64_t> versions;  // answers per version named (any phase)
};

class ScenarioStats {
 public:
  ScenarioStats(std::string name, const std::atomic<Phase>* phase);

  // Counts `sample` when the phase is kMeasure; a non-OK status is an error always.
  void Record(const Sample& sample);
  // A wrong answer (any phase), with a message kept for the report.
  void Error(const std::string& message);
  // An answer named `version`.
  void SawVersion(uint64_t version);
  // Measured operations so far (for --max-requests).
  uint64_t measured() const { return measured_.load(std::memory_order_relaxed); }
  uint64_t errors() const;

  ScenarioTotals Totals() const;
  const std::string& name() const { return totals_.name; }  // set once, at construction

 private:
  const std::atomic<Phase>* phase_;
  mutable std::mutex mutex_;
  ScenarioTotals totals_;
  std::atomic<uint64_t> measured_{0};
};

}  // namespace cmaps::load

#endif  // CMAPS_CLIENT_LOAD_SCENARIO_STATS_H_
