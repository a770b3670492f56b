// Runs the scenarios: a closed loop (each scenario keeps its concurrency of operations
// in flight) or an open loop (Poisson arrivals at --open-loop-rate, latency from the
// scheduled start, so a server that falls behind is not flattered). Warm-up first
// (answers checked, latencies discarded), then the measured phase, bounded by
// --duration and --max-requests, with the optional swap at --swap-at; then it stops
// starting operations and waits for those in flight.
#ifndef CMAPS_CLIENT_LOAD_DRIVER_H_
#define CMAPS_CLIENT_LOAD_DRIVER_H_

#include <sys/types.h>

#include <atomic>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "absl/status/statusor.h"
#include "scenario.h"

namespace cmaps::load {

struct SwapResult {
  bool scheduled = false;
  bool ok = false;
  double started_at = 0;  // seconds into the measured phase
  double seconds = 0;     // upload to the new version's commit
  uint64_t version = 0;
  std::string error;
};

struct RunResult {
  double warmup_seconds = 0;
  double measured_seconds = 0;
  double server_cpu_seconds = -1;  // in the measured phase; < 0 when not local
  long server_peak_rss_kb = -1;
  int64_t dropped = 0;  // open loop: arrivals refused at the in-flight cap
  bool drained = true;  // every operation ended after the run
  SwapResult swap;
};

class Driver {
 public:
  using Swap = std::function<absl::StatusOr<uint64_t>()>;
  // `server_pid` <= 0: the server is not a local child (no CPU or RSS figures).
  // `phase` is the one the scenarios' stats read; the driver sets it.
  Driver(const LoadOptions& options, std::vector<Scenario*> scenarios,
         std::atomic<Phase>* phase, pid_t server_pid, Swap swap);
  ~Driver();

  RunResult Run();

 private:
  void Launch(int scenario, Clock::time_point intended);
  void OneEnded(int scenario);
  void ClosedLoopDone(int scenario);
  void OpenLoop(int scenario, uint64_t seed);
  void RunSwap(Clock::time_point at, Clock::time_point measure_start);
  bool MaxRequestsReached() const;
  void Measure(Clock::time_point start, RunResult& result);

  const LoadOptions& options_;
  const std::vector<Scenario*> scenarios_;
  const pid_t server_pid_;
  const Swap swap_;
  std::atomic<Phase>* const phase_;
  std::atomic<bool> running_{true};
  std::atomic<uint64_t> launches_{0};
  std::vector<std::unique_ptr<std::atomic<int>>> in_flight_;  // per scenario
  std::atomic<int64_t> dropped_{0};
  std::mutex mutex_;
  std::condition_variable ended_;
  int total_in_flight_ = 0;  // mutex_
  std::vector<std::thread> threads_;
  std::thread swap_thread_;
  SwapResult swap_result_;
};

}  // namespace cmaps::load

#endif  // CMAPS_CLIENT_LOAD_DRIVER_H_
