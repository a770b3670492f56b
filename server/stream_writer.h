// The server-streaming reactor every streaming answer of the server is built on:
// exactly one write in flight (a slow reader holds one message, never a queue),
// slow steps on the worker pool (never in a reaction), and Finish exactly once.
//
// A subclass produces its messages with Next() (fast, called from reactions and pool
// threads, never two at once) and says kNeedsWork when it needs a slow step first;
// Work() then runs on the pool. The client's cancellation and deadline are checked
// between steps. Finish is always the last thing done with `this` (OnDone deletes it).
#ifndef CMAPS_SERVER_STREAM_WRITER_H_
#define CMAPS_SERVER_STREAM_WRITER_H_

#include <grpcpp/grpcpp.h>

#include "grpc_status.h"
#include "worker_pool.h"

namespace cmaps::server {

enum class Produced { kMessage, kEnd, kNeedsWork };

template <typename Message>
class StreamWriter : public grpc::ServerWriteReactor<Message> {
 public:
  StreamWriter(grpc::CallbackServerContext* context, WorkerPool* pool)
      : context_(context), pool_(pool) {}

  // Call once, at the end of the subclass's constructor.
  void Start() { Drive(); }

  // Finishes at once with `status` (an invalid request), instead of Start().
  void Refuse(const grpc::Status& status) { this->Finish(status); }

 protected:
  // The next message into *out (kMessage), the end (kEnd: Finish with end_status_),
  // or kNeedsWork: Work() must run first.
  virtual Produced Next(Message* out) = 0;
  virtual grpc::Status Work() { return grpc::Status::OK; }

  grpc::CallbackServerContext* context() const { return context_; }
  grpc::Status end_status_ = grpc::Status::OK;

 private:
  void OnWriteDone(bool ok) override {
    if (!ok) {
      this->Finish(grpc::Status(grpc::StatusCode::CANCELLED, "the client went away"));
      return;
    }
    Drive();
  }
  void OnDone() override { delete this; }

  void Drive() {
    if (context_->IsCancelled()) {
      this->Finish(grpc::Status(grpc::StatusCode::CANCELLED, "cancelled by the client"));
      return;
    }
    switch (Next(&message_)) {
      case Produced::kMessage:
        this->StartWrite(&message_);
        return;
      case Produced::kEnd:
        this->Finish(end_status_);
        return;
      case Produced::kNeedsWork:
        if (!pool_->TrySubmit([this] {
              const grpc::Status status = Work();
              if (!status.ok()) {
                this->Finish(status);
              } else {
                Drive();
              }
            })) {
          this->Finish(ServerBusy());
        }
        return;
    }
  }

  grpc::CallbackServerContext* const context_;
  WorkerPool* const pool_;
  Message message_;
};

}  // namespace cmaps::server

#endif  // CMAPS_SERVER_STREAM_WRITER_H_
