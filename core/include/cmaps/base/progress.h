// Progress of long work, reported by core stages to whoever drives them (the CLI's
// stderr display, the server's progress stream). Implementations must be thread-safe:
// stages report from OpenMP workers.
#ifndef CMAPS_BASE_PROGRESS_H_
#define CMAPS_BASE_PROGRESS_H_

#include <string_view>

namespace cmaps {

class ProgressSink {
 public:
  virtual ~ProgressSink() = default;
  // A new stage starts; `total` units of work follow (0 when unknown).
  virtual void BeginStage(std::string_view stage, int total) = 0;
  // `done` of the current stage's units are finished.
  virtual void Advance(int done) = 0;
  // A line for the user (a skipped file, a stopping criterion, ...).
  virtual void Note(std::string_view message) = 0;
  // Polled between units of work: true when the caller wants the work stopped.
  virtual bool Cancelled() const { return false; }
};

// Reports nothing.
class NullProgress final : public ProgressSink {
 public:
  void BeginStage(std::string_view, int) override {}
  void Advance(int) override {}
  void Note(std::string_view) override {}
};

}  // namespace cmaps

#endif  // CMAPS_BASE_PROGRESS_H_
