#include "stderr_progress.h"

#include <unistd.h>

#include <cstdio>

#include "absl/strings/str_format.h"

namespace cmaps::cli {

StderrProgress::StderrProgress(bool quiet)
    : quiet_(quiet), terminal_(::isatty(STDERR_FILENO) == 1) {}

StderrProgress::~StderrProgress() {
  std::lock_guard lock(mutex_);
  FinishLine();
}

void StderrProgress::FinishLine() {
  if (quiet_ || stage_.empty()) return;
  const double seconds =
      std::chrono::duration<double>(Clock::now() - stage_start_).count();
  std::fprintf(stderr, "%s[%s] %d/%d done in %.2fs\n", terminal_ ? "\r\033[K" : "",
               stage_.c_str(), done_, total_, seconds);
  stage_.clear();
}

std::string StderrProgress::Status(Clock::time_point now) const {
  const double elapsed = std::chrono::duration<double>(now - stage_start_).count();
  std::string status = absl::StrFormat("%d/%d, %.1fs elapsed", done_, total_, elapsed);
  if (done_ > 0 && done_ < total_) {
    absl::StrAppendFormat(&status, ", ~%.1fs left", elapsed / done_ * (total_ - done_));
  }
  return status;
}

void StderrProgress::BeginStage(std::string_view stage, int total) {
  std::lock_guard lock(mutex_);
  FinishLine();
  stage_ = std::string(stage);
  total_ = total;
  done_ = 0;
  stage_start_ = last_draw_ = Clock::now();
  if (!quiet_ && !terminal_)
    std::fprintf(stderr, "[%s] started (%d)\n", stage_.c_str(), total);
}

void StderrProgress::Advance(int done) {
  std::lock_guard lock(mutex_);
  const int previous = done_;
  done_ = std::max(done_, done);
  if (quiet_) return;
  const Clock::time_point now = Clock::now();
  if (!terminal_) {
    // A line each time a new tenth of the stage is done (not at the end: FinishLine).
    if (total_ <= 0 || done_ >= total_ || done_ * 10 / total_ == previous * 10 / total_) {
      return;
    }
    std::fprintf(stderr, "[%s] %s\n", stage_.c_str(), Status(now).c_str());
    return;
  }
  if (now - last_draw_ < std::chrono::milliseconds(100) && done_ < total_) return;
  last_draw_ = now;
  std::fprintf(stderr, "\r\033[K[%s] %s", stage_.c_str(), Status(now).c_str());
  std::fflush(stderr);
}

void StderrProgress::Note(std::string_view message) {
  std::lock_guard lock(mutex_);
  if (quiet_) return;
  std::fprintf(stderr, "%s%.*s\n", terminal_ ? "\r\033[K" : "",
               static_cast<int>(message.size()), message.data());
}

}  // namespace cmaps::cli
