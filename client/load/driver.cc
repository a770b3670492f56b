#include "driver.h"

#include <cmath>

#include "proc_stats.h"

namespace cmaps::load {
namespace {

double Since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

Clock::time_point After(Clock::time_point start, double seconds) {
  return start + std::chrono::nanoseconds(static_cast<int64_t>(seconds * 1e9));
}

constexpr int kOpenLoopMaxInFlight = 4096;

}  // namespace

Driver::Driver(const LoadOptions& options, std::vector<Scenario*> scenarios,
               std::atomic<Phase>* phase, pid_t server_pid, Swap swap)
    : options_(options),
      scenarios_(std::move(scenarios)),
      server_pid_(server_pid),
      swap_(std::move(swap)),
      phase_(phase) {
  for (size_t s = 0; s < scenarios_.size(); ++s) {
    in_flight_.push_back(std::make_unique<std::atomic<int>>(0));
  }
}

Driver::~Driver() {
  running_ = false;
  for (std::thread& thread : threads_) {
    if (thread.joinable()) thread.join();
  }
  if (swap_thread_.joinable()) swap_thread_.join();
}

void Driver::Launch(int scenario, Clock::time_point intended) {
  {
    std::lock_guard lock(mutex_);
    ++total_in_flight_;
  }
  in_flight_[scenario]->fetch_add(1);
  const uint64_t n = launches_.fetch_add(1);
  const int client = static_cast<int>(n % options_.clients);
  const uint64_t seed = options_.seed * 0x100000001b3ULL + n;
  const bool closed = options_.open_loop_rate <= 0;
  scenarios_[scenario]->Start(client, seed, intended, [this, scenario, closed] {
    if (closed) {
      ClosedLoopDone(scenario);
    } else {
      OneEnded(scenario);
    }
  });
}

void Driver::OneEnded(int scenario) {
  in_flight_[scenario]->fetch_sub(1);
  std::lock_guard lock(mutex_);
  if (--total_in_flight_ == 0) ended_.notify_all();
}

void Driver::ClosedLoopDone(int scenario) {
  if (running_.load() && !MaxRequestsReached()) Launch(scenario, Clock::now());
  OneEnded(scenario);
}

void Driver::OpenLoop(int scenario, uint64_t seed) {
  Rng rng(seed);
  Clock::time_point next = Clock::now();
  while (running_.load()) {
    next = After(next, -std::log(1.0 - rng.Uniform()) / options_.open_loop_rate);
    std::this_thread::sleep_until(next);
    if (!running_.load()) break;
    if (in_flight_[scenario]->load() >= kOpenLoopMaxInFlight) {
      ++dropped_;
      continue;
    }
    Launch(scenario, next);
  }
}

void Driver::RunSwap(Clock::time_point at, Clock::time_point measure_start) {
  std::this_thread::sleep_until(at);
  swap_result_.started_at = Since(measure_start);
  const Clock::time_point start = Clock::now();
  absl::StatusOr<uint64_t> version = swap_();
  swap_result_.seconds = Since(start);
  swap_result_.ok = version.ok();
  if (version.ok()) {
    swap_result_.version = *version;
  } else {
    swap_result_.error = std::string(version.status().message());
  }
}

bool Driver::MaxRequestsReached() const {
  if (options_.max_requests <= 0) return false;
  uint64_t measured = 0;
  for (Scenario* scenario : scenarios_) measured += scenario->stats().measured();
  return measured >= static_cast<uint64_t>(options_.max_requests);
}

void Driver::Measure(Clock::time_point start, RunResult& result) {
  const absl::StatusOr<double> cpu_before =
      server_pid_ > 0 ? ProcessCpuSeconds(server_pid_) : absl::StatusOr<double>(-1.0);
  if (options_.swap_at_seconds >= 0) {
    swap_result_.scheduled = true;
    swap_thread_ = std::thread(&Driver::RunSwap, this,
                               After(start, options_.swap_at_seconds), start);
  }
  const Clock::time_point end = After(start, options_.duration_seconds);
  while (Clock::now() < end && !MaxRequestsReached()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  result.measured_seconds = Since(start);
  *phase_ = Phase::kDrain;
  if (server_pid_ > 0 && cpu_before.ok()) {
    const absl::StatusOr<double> cpu_after = ProcessCpuSeconds(server_pid_);
    if (cpu_after.ok()) result.server_cpu_seconds = *cpu_after - *cpu_before;
  }
}

RunResult Driver::Run() {
  RunResult result;
  const Clock::time_point warmup = Clock::now();
  for (size_t s = 0; s < scenarios_.size(); ++s) {
    const int scenario = static_cast<int>(s);
    if (options_.open_loop_rate > 0) {
      threads_.emplace_back(&Driver::OpenLoop, this, scenario, options_.seed + 7919 * s);
      continue;
    }
    const int slots = ScenarioConcurrency(scenarios_[s]->stats().name(), options_);
    for (int k = 0; k < slots; ++k) Launch(scenario, Clock::now());
  }
  std::this_thread::sleep_until(After(warmup, options_.warmup_seconds));
  result.warmup_seconds = Since(warmup);
  *phase_ = Phase::kMeasure;
  Measure(Clock::now(), result);
  running_ = false;
  for (std::thread& thread : threads_) thread.join();
  threads_.clear();
  {
    std::unique_lock lock(mutex_);
    result.drained = ended_.wait_for(
        lock, std::chrono::duration<double>(options_.deadline_seconds + 10),
        [this] { return total_in_flight_ == 0; });
  }
  if (swap_thread_.joinable()) swap_thread_.join();
  result.swap = swap_result_;
  result.dropped = dropped_.load();
  if (server_pid_ > 0) {
    const absl::StatusOr<long> rss = ProcessPeakRssKb(server_pid_);
    if (rss.ok()) result.server_peak_rss_kb = *rss;
  }
  return result;
}

}  // namespace cmaps::load
