// One build of a collection started over RPC: its inputs, its progress as watchers see
// it, and its end (a new version, a failure or a cancellation). The job's record
// (jobs/<id>.job) is written at each change of state, so that after a restart a job
// that was running is reported as failed, not forgotten.
#ifndef CMAPS_SERVER_BUILD_JOB_H_
#define CMAPS_SERVER_BUILD_JOB_H_

#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "absl/strings/string_view.h"
#include "cmaps/base/progress.h"
#include "cmaps/pipeline/build_pipeline.h"
#include "cmaps/v1/collections.pb.h"

namespace cmaps::server {

// Told when a job changes (from the job's thread, with no lock of the job held).
class JobObserver {
 public:
  virtual ~JobObserver() = default;
  virtual void OnJobChanged() = 0;
};

struct BuildRequest {
  std::string collection;
  BuildOptions options;
  CollectionBytes input;
};

class BuildJob final : public ProgressSink {
 public:
  BuildJob(std::string id, std::string collection);

  const std::string& id() const { return id_; }
  const std::string& collection() const { return collection_; }

  // The job as a BuildEvent, with the notes from `first_note` on. `sequence` (may be
  // null) receives a counter that grows with every change.
  v1::BuildEvent Event(size_t first_note, uint64_t* sequence) const;
  size_t num_notes() const;
  v1::JobState state() const;
  bool finished() const;

  void Subscribe(std::weak_ptr<JobObserver> observer);
  void RequestCancel() { cancel_requested_ = true; }

  // Transitions, called by BuildJobs.
  void MarkRunning();
  void MarkSucceeded(uint64_t version, std::string summary_json);
  void MarkFailed(v1::JobState state, const absl::Status& error);

  // ProgressSink, called by the pipeline (from several threads).
  void BeginStage(std::string_view stage, int total) override;
  void Advance(int done) override;
  void Note(std::string_view message) override;
  bool Cancelled() const override { return cancel_requested_.load(); }

 private:
  using Clock = std::chrono::steady_clock;
  // Bumps the sequence; tells observers when `force` or 100 ms have passed since the
  // last time (progress ticks would otherwise wake watchers thousands of times).
  void Changed(std::unique_lock<std::mutex>& lock, bool force);

  const std::string id_;
  const std::string collection_;
  std::atomic<bool> cancel_requested_{false};
  mutable std::mutex mutex_;
  v1::JobState state_ = v1::JOB_STATE_QUEUED;
  std::string stage_;
  int done_ = 0;
  int total_ = 0;
  std::vector<std::string> notes_;
  std::optional<Clock::time_point> started_;
  double elapsed_ = 0.0;  // frozen at the end
  uint64_t version_ = 0;
  std::string summary_json_;
  absl::Status error_;
  uint64_t sequence_ = 0;
  Clock::time_point last_notified_{};
  std::vector<std::weak_ptr<JobObserver>> observers_;
};

}  // namespace cmaps::server

#endif  // CMAPS_SERVER_BUILD_JOB_H_
