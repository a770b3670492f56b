// Progress display on stderr for long stages: one line per stage that is rewritten in
// place on a terminal, and plain lines otherwise (start and end of each stage, and one
// per tenth of the stage, for logs such as a Kubernetes pod's). Both show done/total and,
// once a unit is done, an estimate of the time left (the stage's elapsed time per unit
// so far, times the units left).
#ifndef CMAPS_CLIENT_STDERR_PROGRESS_H_
#define CMAPS_CLIENT_STDERR_PROGRESS_H_

#include <chrono>
#include <mutex>
#include <string>

#include "cmaps/base/progress.h"

namespace cmaps::cli {

class StderrProgress final : public ProgressSink {
  using Clock = std::chrono::steady_clock;

 public:
  explicit StderrProgress(bool quiet = false);
  ~StderrProgress() override;
  void BeginStage(std::string_view stage, int total) override;
  void Advance(int done) override;
  void Note(std::string_view message) override;

 private:
  void FinishLine();
  // "12/40, 3.1s elapsed, ~9.0s left" (no estimate before the first unit).
  std::string Status(Clock::time_point now) const;
  const bool quiet_;
  const bool terminal_;
  std::mutex mutex_;
  std::string stage_;
  int total_ = 0;
  int done_ = 0;
  Clock::time_point stage_start_;
  Clock::time_point last_draw_;
};

}  // namespace cmaps::cli

#endif  // CMAPS_CLIENT_STDERR_PROGRESS_H_
