#include "build_job.h"

#include "absl/strings/string_view.h"
#include "grpc_status.h"

namespace cmaps::server {

BuildJob::BuildJob(std::string id, std::string collection)
    : id_(std::move(id)), collection_(std::move(collection)) {}

v1::BuildEvent BuildJob::Event(size_t first_note, uint64_t* sequence) const {
  std::lock_guard lock(mutex_);
  v1::BuildEvent event;
  event.set_job_id(id_);
  event.set_state(state_);
  event.set_stage(stage_);
  event.set_done(done_);
  event.set_total(total_);
  const bool running = state_ == v1::JOB_STATE_RUNNING && started_;
  event.set_elapsed_seconds(
      running ? std::chrono::duration<double>(Clock::now() - *started_).count()
              : elapsed_);
  for (size_t k = first_note; k < notes_.size(); ++k) event.add_notes(notes_[k]);
  event.set_version(version_);
  event.set_summary_json(summary_json_);
  if (!error_.ok()) ToItemStatus(ToGrpcStatus(error_), event.mutable_error());
  if (sequence != nullptr) *sequence = sequence_;
  return event;
}

size_t BuildJob::num_notes() const {
  std::lock_guard lock(mutex_);
  return notes_.size();
}

v1::JobState BuildJob::state() const {
  std::lock_guard lock(mutex_);
  return state_;
}

bool BuildJob::finished() const {
  const v1::JobState s = state();
  return s == v1::JOB_STATE_SUCCEEDED || s == v1::JOB_STATE_FAILED ||
         s == v1::JOB_STATE_CANCELLED;
}

void BuildJob::Subscribe(std::weak_ptr<JobObserver> observer) {
  std::lock_guard lock(mutex_);
  observers_.push_back(std::move(observer));
}

void BuildJob::MarkRunning() {
  std::unique_lock lock(mutex_);
  state_ = v1::JOB_STATE_RUNNING;
  started_ = Clock::now();
  Changed(lock, true);
}

void BuildJob::MarkSucceeded(uint64_t version, std::string summary_json) {
  std::unique_lock lock(mutex_);
  state_ = v1::JOB_STATE_SUCCEEDED;
  version_ = version;
  summary_json_ = std::move(summary_json);
  if (started_)
    elapsed_ = std::chrono::duration<double>(Clock::now() - *started_).count();
  Changed(lock, true);
}

void BuildJob::MarkFailed(v1::JobState state, const absl::Status& error) {
  std::unique_lock lock(mutex_);
  state_ = state;
  error_ = error;
  if (started_)
    elapsed_ = std::chrono::duration<double>(Clock::now() - *started_).count();
  Changed(lock, true);
}

void BuildJob::BeginStage(std::string_view stage, int total) {
  std::unique_lock lock(mutex_);
  stage_ = std::string(stage);
  total_ = total;
  done_ = 0;
  Changed(lock, true);
}

void BuildJob::Advance(int done) {
  std::unique_lock lock(mutex_);
  done_ = std::max(done_, done);  // OpenMP workers may report out of order
  // The end of a stage is always told, or a watcher would see "5/6" before the next.
  Changed(lock, total_ > 0 && done_ >= total_);
}

void BuildJob::Note(std::string_view message) {
  std::unique_lock lock(mutex_);
  notes_.emplace_back(message);
  Changed(lock, true);
}

void BuildJob::Changed(std::unique_lock<std::mutex>& lock, bool force) {
  ++sequence_;
  const Clock::time_point now = Clock::now();
  if (!force && now - last_notified_ < std::chrono::milliseconds(100)) return;
  last_notified_ = now;
  std::vector<std::shared_ptr<JobObserver>> observers;
  for (auto it = observers_.begin(); it != observers_.end();) {
    if (std::shared_ptr<JobObserver> observer = it->lock()) {
      observers.push_back(std::move(observer));
      ++it;
    } else {
      it = observers_.erase(it);
    }
  }
  lock.unlock();
  for (const auto& observer : observers) observer->OnJobChanged();
}

}  // namespace cmaps::server
