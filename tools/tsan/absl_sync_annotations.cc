// ThreadSanitizer builds only (CMAPS_TSAN links this file into every executable):
// tells TSan about the locks of Debian's Abseil, which is not built with TSan.
//
// gRPC synchronises everything with absl::Mutex and absl::CondVar (GPR_ABSEIL_SYNC:
// grpc::internal::Mutex, grpc_core::Mutex and gpr_mu are all absl::Mutex). Their code is
// in the uninstrumented libabsl_synchronization.so and waits on futexes, so TSan sees no
// happens-before edge through them and reports every hand-off between gRPC's threads and
// the reactors of the server and clients as a race (docs/SANITIZERS.md). An instrumented
// Abseil calls TSan's mutex annotations inside these functions; here the executable
// defines the same symbols instead (ELF interposition: every call through the PLT, from
// gRPC, gpr or Abseil's other libraries, lands here), forwards to the library's own
// definition and adds the edges:
//   - acquiring (Lock, ReaderLock, a successful TryLock, LockWhen*) acquires the mutex's
//     address after the library returns;
//   - releasing (Unlock, ReaderUnlock) releases it first;
//   - waiting (Await*, CondVar::Wait*) releases before and acquires after, since the
//     mutex is given up and taken again inside;
//   - Notification::Notify releases, a WaitForNotification* that saw it acquires
//     (HasBeenNotified is not annotated: its atomic has no address to pair with here).
// Release / acquire is the happens-before a mutex gives; TSan's lock-order checks are not
// modelled (readers also order each other, which can only hide races between two reads).
// gRPC's hand-offs through its own atomics (its completion queues) are annotated in
// grpc_completion_annotations.cc.
#include <sanitizer/tsan_interface.h>

#include <string>

#include "absl/synchronization/mutex.h"
#include "absl/synchronization/notification.h"
#include "real_symbol.h"

namespace {

// The library's definition of absl::<inline namespace>::<rest>, by its mangled name
// (`rest` is the Itanium mangling after the namespace, with NS0_ for the namespace;
// `konst` for a const member function).
template <typename Function>
Function Real(const char* rest, bool konst = false) {
  return cmaps::tsan::RealSymbol<Function>(std::string(konst ? "_ZNK" : "_ZN") +
                                           cmaps::tsan::MangledAbsl() + rest);
}

using MutexFn = void (*)(absl::Mutex*);
using MutexTryFn = bool (*)(absl::Mutex*);
using ConditionFn = void (*)(absl::Mutex*, const absl::Condition&);
using TimeoutFn = bool (*)(absl::Mutex*, const absl::Condition&, absl::Duration);
using DeadlineFn = bool (*)(absl::Mutex*, const absl::Condition&, absl::Time);
using WaitFn = void (*)(absl::CondVar*, absl::Mutex*);
using WaitTimeoutFn = bool (*)(absl::CondVar*, absl::Mutex*, absl::Duration);
using WaitDeadlineFn = bool (*)(absl::CondVar*, absl::Mutex*, absl::Time);
using NotifyFn = void (*)(absl::Notification*);
using NotifiedFn = void (*)(const absl::Notification*);
using NotifiedTimeoutFn = bool (*)(const absl::Notification*, absl::Duration);
using NotifiedDeadlineFn = bool (*)(const absl::Notification*, absl::Time);

}  // namespace

namespace absl {

void Mutex::Lock() {
  static const MutexFn real = Real<MutexFn>("5Mutex4LockEv");
  real(this);
  __tsan_acquire(this);
}
void Mutex::ReaderLock() {
  static const MutexFn real = Real<MutexFn>("5Mutex10ReaderLockEv");
  real(this);
  __tsan_acquire(this);
}
bool Mutex::TryLock() {
  static const MutexTryFn real = Real<MutexTryFn>("5Mutex7TryLockEv");
  const bool locked = real(this);
  if (locked) __tsan_acquire(this);
  return locked;
}
bool Mutex::ReaderTryLock() {
  static const MutexTryFn real = Real<MutexTryFn>("5Mutex13ReaderTryLockEv");
  const bool locked = real(this);
  if (locked) __tsan_acquire(this);
  return locked;
}
void Mutex::Unlock() {
  static const MutexFn real = Real<MutexFn>("5Mutex6UnlockEv");
  __tsan_release(this);
  real(this);
}
void Mutex::ReaderUnlock() {
  static const MutexFn real = Real<MutexFn>("5Mutex12ReaderUnlockEv");
  __tsan_release(this);
  real(this);
}

void Mutex::LockWhen(const Condition& cond) {
  static const ConditionFn real = Real<ConditionFn>("5Mutex8LockWhenERKNS0_9ConditionE");
  real(this, cond);
  __tsan_acquire(this);
}
void Mutex::ReaderLockWhen(const Condition& cond) {
  static const ConditionFn real =
      Real<ConditionFn>("5Mutex14ReaderLockWhenERKNS0_9ConditionE");
  real(this, cond);
  __tsan_acquire(this);
}
bool Mutex::LockWhenWithTimeout(const Condition& cond, Duration timeout) {
  static const TimeoutFn real =
      Real<TimeoutFn>("5Mutex19LockWhenWithTimeoutERKNS0_9ConditionENS0_8DurationE");
  const bool met = real(this, cond, timeout);
  __tsan_acquire(this);  // held on return whether or not the condition holds
  return met;
}
bool Mutex::LockWhenWithDeadline(const Condition& cond, Time deadline) {
  static const DeadlineFn real =
      Real<DeadlineFn>("5Mutex20LockWhenWithDeadlineERKNS0_9ConditionENS0_4TimeE");
  const bool met = real(this, cond, deadline);
  __tsan_acquire(this);
  return met;
}
bool Mutex::ReaderLockWhenWithTimeout(const Condition& cond, Duration timeout) {
  static const TimeoutFn real = Real<TimeoutFn>(
      "5Mutex25ReaderLockWhenWithTimeoutERKNS0_9ConditionENS0_8DurationE");
  const bool met = real(this, cond, timeout);
  __tsan_acquire(this);
  return met;
}
bool Mutex::ReaderLockWhenWithDeadline(const Condition& cond, Time deadline) {
  static const DeadlineFn real =
      Real<DeadlineFn>("5Mutex26ReaderLockWhenWithDeadlineERKNS0_9ConditionENS0_4TimeE");
  const bool met = real(this, cond, deadline);
  __tsan_acquire(this);
  return met;
}

void Mutex::Await(const Condition& cond) {
  static const ConditionFn real = Real<ConditionFn>("5Mutex5AwaitERKNS0_9ConditionE");
  __tsan_release(this);
  real(this, cond);
  __tsan_acquire(this);
}
bool Mutex::AwaitWithTimeout(const Condition& cond, Duration timeout) {
  static const TimeoutFn real =
      Real<TimeoutFn>("5Mutex16AwaitWithTimeoutERKNS0_9ConditionENS0_8DurationE");
  __tsan_release(this);
  const bool met = real(this, cond, timeout);
  __tsan_acquire(this);
  return met;
}
bool Mutex::AwaitWithDeadline(const Condition& cond, Time deadline) {
  static const DeadlineFn real =
      Real<DeadlineFn>("5Mutex17AwaitWithDeadlineERKNS0_9ConditionENS0_4TimeE");
  __tsan_release(this);
  const bool met = real(this, cond, deadline);
  __tsan_acquire(this);
  return met;
}

void CondVar::Wait(Mutex* mu) {
  static const WaitFn real = Real<WaitFn>("7CondVar4WaitEPNS0_5MutexE");
  __tsan_release(mu);
  real(this, mu);
  __tsan_acquire(mu);
}
bool CondVar::WaitWithTimeout(Mutex* mu, Duration timeout) {
  static const WaitTimeoutFn real =
      Real<WaitTimeoutFn>("7CondVar15WaitWithTimeoutEPNS0_5MutexENS0_8DurationE");
  __tsan_release(mu);
  const bool timed_out = real(this, mu, timeout);
  __tsan_acquire(mu);
  return timed_out;
}
bool CondVar::WaitWithDeadline(Mutex* mu, Time deadline) {
  static const WaitDeadlineFn real =
      Real<WaitDeadlineFn>("7CondVar16WaitWithDeadlineEPNS0_5MutexENS0_4TimeE");
  __tsan_release(mu);
  const bool timed_out = real(this, mu, deadline);
  __tsan_acquire(mu);
  return timed_out;
}

void Notification::Notify() {
  static const NotifyFn real = Real<NotifyFn>("12Notification6NotifyEv");
  __tsan_release(this);
  real(this);
}
void Notification::WaitForNotification() const {
  static const NotifiedFn real =
      Real<NotifiedFn>("12Notification19WaitForNotificationEv", true);
  real(this);
  __tsan_acquire(const_cast<Notification*>(this));
}
bool Notification::WaitForNotificationWithTimeout(Duration timeout) const {
  static const NotifiedTimeoutFn real = Real<NotifiedTimeoutFn>(
      "12Notification30WaitForNotificationWithTimeoutENS0_8DurationE", true);
  const bool notified = real(this, timeout);
  if (notified) __tsan_acquire(const_cast<Notification*>(this));
  return notified;
}
bool Notification::WaitForNotificationWithDeadline(Time deadline) const {
  static const NotifiedDeadlineFn real = Real<NotifiedDeadlineFn>(
      "12Notification31WaitForNotificationWithDeadlineENS0_4TimeE", true);
  const bool notified = real(this, deadline);
  if (notified) __tsan_acquire(const_cast<Notification*>(this));
  return notified;
}

}  // namespace absl
