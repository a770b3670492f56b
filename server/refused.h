// Reactors that answer at once with an error: for requests refused before any work
// (bad arguments, a missing token), whatever the RPC's streaming kind; and the unary
// answers finished at once or from the worker pool.
#ifndef CMAPS_SERVER_REFUSED_H_
#define CMAPS_SERVER_REFUSED_H_

#include <grpcpp/grpcpp.h>

#include <functional>

#include "grpc_status.h"
#include "worker_pool.h"

namespace cmaps::server {

template <typename Message>
class RefusedWrite final : public grpc::ServerWriteReactor<Message> {
 public:
  explicit RefusedWrite(const grpc::Status& status) { this->Finish(status); }
  void OnDone() override { delete this; }
};

template <typename Message>
class RefusedRead final : public grpc::ServerReadReactor<Message> {
 public:
  explicit RefusedRead(const grpc::Status& status) { this->Finish(status); }
  void OnDone() override { delete this; }
};

template <typename Request, typename Response>
class RefusedBidi final : public grpc::ServerBidiReactor<Request, Response> {
 public:
  explicit RefusedBidi(const grpc::Status& status) { this->Finish(status); }
  void OnDone() override { delete this; }
};

// Finishes the default unary reactor of `context` with `status`.
inline grpc::ServerUnaryReactor* FinishUnary(grpc::CallbackServerContext* context,
                                             const grpc::Status& status) {
  grpc::ServerUnaryReactor* reactor = context->DefaultReactor();
  reactor->Finish(status);
  return reactor;
}

// Finishes the default unary reactor of `context` with what `work` returns, run on
// `pool`; ServerBusy() at once when the pool's queue is full.
inline grpc::ServerUnaryReactor* FinishUnaryOnPool(grpc::CallbackServerContext* context,
                                                   WorkerPool& pool,
                                                   std::function<grpc::Status()> work) {
  grpc::ServerUnaryReactor* reactor = context->DefaultReactor();
  if (!pool.TrySubmit([reactor, work = std::move(work)] { reactor->Finish(work()); })) {
    reactor->Finish(ServerBusy());
  }
  return reactor;
}

}  // namespace cmaps::server

#endif  // CMAPS_SERVER_REFUSED_H_
