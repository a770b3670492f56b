// ThreadSanitizer builds only (CMAPS_TSAN links this file into every executable):
// tells TSan about the hand-offs of Debian's gRPC, which is not built with TSan.
//
// An operation on a call is started with a tag on one thread (grpc_call_start_batch,
// or a server's request for the next call) and completed on another, which runs the
// tag's callback (the callback API's reactors) or returns it from a completion queue
// (the synchronous API). gRPC orders the two through atomics inside libgrpc, which TSan
// cannot see, so every reactor and every CallOpSet of gRPC's headers compiled into the
// program was reported racing with itself from one callback to the next
// (docs/SANITIZERS.md). The executable defines these functions instead of the library
// (ELF interposition, as in absl_sync_annotations.cc) and adds what gRPC guarantees:
//   - starting an operation releases its tag;
//   - completing it (grpc_cq_end_op, on the completing thread, before the callback is
//     run or queued) acquires the tag, and releases it again for the thread that takes
//     the event from the queue;
//   - taking an event (grpc_completion_queue_next, _pluck) acquires its tag;
//   - a server call's OnDone and OnCancel run after the last decrement of its counters
//     (callbacks_outstanding_, on_cancel_conditions_remaining_: acq_rel atomics), some
//     of which are compiled into libgrpc++ and so invisible: the functions that run
//     them (ScheduleOnDone, CallOnCancel) acquire the counter, and with it every
//     decrement the program's own copy of gRPC's headers made.
// Writes made after an operation was started are not covered: they still race with its
// completion, as they should.
#include <grpc/grpc.h>
#include <grpcpp/support/server_callback.h>
#include <sanitizer/tsan_interface.h>

#include <utility>

#include "absl/status/status.h"
#include "real_symbol.h"

struct grpc_cq_completion;

// libgrpc's internal completion entry (src/core/lib/surface/completion_queue.h), exported
// and called through the PLT from the rest of the library; grpc_error_handle is
// absl::Status in gRPC 1.51.
void grpc_cq_end_op(grpc_completion_queue* cq, void* tag, absl::Status error,
                    void (*done)(void* done_arg, grpc_cq_completion* storage),
                    void* done_arg, grpc_cq_completion* storage, bool internal);

namespace {

using cmaps::tsan::RealSymbol;

// Tags are addresses of gRPC's or the program's objects; a null tag orders nothing.
void Release(void* tag) {
  if (tag != nullptr) __tsan_release(tag);
}
void Acquire(void* tag) {
  if (tag != nullptr) __tsan_acquire(tag);
}

// grpc_cq_end_op's mangled name, whose absl::Status carries Abseil's inline namespace.
std::string EndOpName() {
  return "_Z14grpc_cq_end_opP21grpc_completion_queuePvN" + cmaps::tsan::MangledAbsl() +
         "6StatusEPFvS1_P18grpc_cq_completionES1_S6_b";
}

}  // namespace

void grpc_cq_end_op(grpc_completion_queue* cq, void* tag, absl::Status error,
                    void (*done)(void* done_arg, grpc_cq_completion* storage),
                    void* done_arg, grpc_cq_completion* storage, bool internal) {
  static const auto real = RealSymbol<decltype(&grpc_cq_end_op)>(EndOpName());
  Acquire(tag);
  Release(tag);
  real(cq, tag, std::move(error), done, done_arg, storage, internal);
}

extern "C" {

grpc_call_error grpc_call_start_batch(grpc_call* call, const grpc_op* ops, size_t nops,
                                      void* tag, void* reserved) {
  static const auto real = RealSymbol<decltype(&grpc_call_start_batch)>(__func__);
  Release(tag);
  return real(call, ops, nops, tag, reserved);
}

grpc_call_error grpc_server_request_call(grpc_server* server, grpc_call** call,
                                         grpc_call_details* details,
                                         grpc_metadata_array* request_metadata,
                                         grpc_completion_queue* cq_bound_to_call,
                                         grpc_completion_queue* cq_for_notification,
                                         void* tag_new) {
  static const auto real = RealSymbol<decltype(&grpc_server_request_call)>(__func__);
  Release(tag_new);
  return real(server, call, details, request_metadata, cq_bound_to_call,
              cq_for_notification, tag_new);
}

grpc_call_error grpc_server_request_registered_call(
    grpc_server* server, void* registered_method, grpc_call** call,
    gpr_timespec* deadline, grpc_metadata_array* request_metadata,
    grpc_byte_buffer** optional_payload, grpc_completion_queue* cq_bound_to_call,
    grpc_completion_queue* cq_for_notification, void* tag_new) {
  static const auto real =
      RealSymbol<decltype(&grpc_server_request_registered_call)>(__func__);
  Release(tag_new);
  return real(server, registered_method, call, deadline, request_metadata,
              optional_payload, cq_bound_to_call, cq_for_notification, tag_new);
}

grpc_event grpc_completion_queue_next(grpc_completion_queue* cq, gpr_timespec deadline,
                                      void* reserved) {
  static const auto real = RealSymbol<decltype(&grpc_completion_queue_next)>(__func__);
  const grpc_event event = real(cq, deadline, reserved);
  if (event.type == GRPC_OP_COMPLETE) Acquire(event.tag);
  return event;
}

grpc_event grpc_completion_queue_pluck(grpc_completion_queue* cq, void* tag,
                                       gpr_timespec deadline, void* reserved) {
  static const auto real = RealSymbol<decltype(&grpc_completion_queue_pluck)>(__func__);
  const grpc_event event = real(cq, tag, deadline, reserved);
  if (event.type == GRPC_OP_COMPLETE) Acquire(event.tag);
  return event;
}

}  // extern "C"

namespace grpc::internal {

void ServerCallbackCall::ScheduleOnDone(bool inline_ondone) {
  static const auto real = RealSymbol<void (*)(ServerCallbackCall*, bool)>(
      "_ZN4grpc8internal18ServerCallbackCall14ScheduleOnDoneEb");
  __tsan_acquire(&callbacks_outstanding_);
  real(this, inline_ondone);
}

void ServerCallbackCall::CallOnCancel(ServerReactor* reactor) {
  static const auto real = RealSymbol<void (*)(ServerCallbackCall*, ServerReactor*)>(
      "_ZN4grpc8internal18ServerCallbackCall12CallOnCancelEPNS0_13ServerReactorE");
  __tsan_acquire(&on_cancel_conditions_remaining_);
  real(this, reactor);
}

}  // namespace grpc::internal
