// Progress display on stderr for long stages: one line per stage that is rewritten in
// place on a terminal, and plain lines (start and end of each stage) otherwise.
#ifndef CMAPS_CLIENT_STDERR_PROGRESS_H_
#define CMAPS_CLIENT_STDERR_PROGRESS_H_

#include <chrono>
#include <mutex>
#include <string>

#include "cmaps/base/progress.h"

namespace cmaps::cli {

class StderrProgress final : public ProgressSink {
 public:
  explicit StderrProgress(bool quiet = false);
  ~StderrProgress() override;
  void BeginStage(std::string_view stage, int total) override;
  void Advance(int done) override;
  void Note(std::string_view message) override;

 private:
  void FinishLine();
  using Clock = std::chrono::steady_clock;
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
