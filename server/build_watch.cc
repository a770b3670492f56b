#include "build_watch.h"

namespace cmaps::server {
namespace {

bool IsFinal(v1::JobState state) {
  return state == v1::JOB_STATE_SUCCEEDED || state == v1::JOB_STATE_FAILED ||
         state == v1::JOB_STATE_CANCELLED;
}

}  // namespace

BuildWatch::BuildWatch(std::shared_ptr<BuildJob> job)
    : job_(std::move(job)), link_(std::make_shared<Link>()) {
  std::lock_guard lock(link_->mutex);
  link_->watch = this;
  job_->Subscribe(link_);
  MaybeWrite();
}

void BuildWatch::Link::OnJobChanged() {
  std::lock_guard lock(mutex);
  if (watch != nullptr) watch->MaybeWrite();
}

void BuildWatch::MaybeWrite() {
  if (writing_ || finished_) return;
  if (final_sent_) {
    finished_ = true;
    Finish(grpc::Status::OK);
    return;
  }
  uint64_t sequence = 0;
  v1::BuildEvent event = job_->Event(sent_notes_, &sequence);
  if (sent_any_ && sequence == sent_sequence_) return;  // nothing new
  sent_any_ = true;
  sent_sequence_ = sequence;
  sent_notes_ += event.notes_size();
  final_sent_ = IsFinal(event.state());
  event_ = std::move(event);
  writing_ = true;
  StartWrite(&event_);
}

void BuildWatch::OnWriteDone(bool ok) {
  std::lock_guard lock(link_->mutex);
  writing_ = false;
  if (!ok) {
    finished_ = true;
    Finish(grpc::Status(grpc::StatusCode::CANCELLED, "the client went away"));
    return;
  }
  MaybeWrite();
}

void BuildWatch::OnCancel() {
  std::lock_guard lock(link_->mutex);
  if (writing_ || finished_) return;  // OnWriteDone(false) finishes
  finished_ = true;
  Finish(grpc::Status(grpc::StatusCode::CANCELLED, "cancelled by the client"));
}

void BuildWatch::OnDone() {
  {
    std::lock_guard lock(link_->mutex);
    link_->watch = nullptr;
  }
  delete this;
}

}  // namespace cmaps::server
