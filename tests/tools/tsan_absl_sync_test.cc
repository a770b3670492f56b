// TSan builds only: data handed from one thread to another through gRPC's and Abseil's
// locks (uninstrumented libraries) carries no race report, because the executable's
// annotations of absl::Mutex (tools/tsan/absl_sync_annotations.cc) give TSan the
// happens-before the lock gives. Without them each case reports a race on `data`, and
// the TSan job runs with halt_on_error=1. (A race after the unlock is still reported:
// checked by hand with a 25-line program, docs/SANITIZERS.md.)
#include <grpc/support/sync.h>
#include <grpc/support/time.h>

#include <thread>

#include "absl/synchronization/mutex.h"
#include "absl/synchronization/notification.h"
#include "gtest/gtest.h"

namespace {

TEST(TsanAbslSyncTest, AHandOffThroughGprMutexAndCondVarIsOrdered) {
  int data = 0;
  int ready = 0;
  gpr_mu mu;
  gpr_cv cv;
  gpr_mu_init(&mu);
  gpr_cv_init(&cv);
  std::thread writer([&] {
    data = 42;  // before the lock: ordered only by the unlock -> lock edge
    gpr_mu_lock(&mu);
    ready = 1;
    gpr_cv_signal(&cv);
    gpr_mu_unlock(&mu);
  });
  gpr_mu_lock(&mu);
  while (!ready) gpr_cv_wait(&cv, &mu, gpr_inf_future(GPR_CLOCK_REALTIME));
  gpr_mu_unlock(&mu);
  EXPECT_EQ(data, 42);
  writer.join();
  gpr_cv_destroy(&cv);
  gpr_mu_destroy(&mu);
}

// absl::Notification's Notify and WaitForNotification lock the mutex inside Abseil's
// library: the calls that must be interposed are the library's own.
TEST(TsanAbslSyncTest, AHandOffThroughAbslNotificationIsOrdered) {
  int data = 0;
  absl::Notification done;
  std::thread writer([&] {
    data = 7;
    done.Notify();
  });
  done.WaitForNotification();
  EXPECT_EQ(data, 7);
  writer.join();
}

TEST(TsanAbslSyncTest, AHandOffThroughAbslMutexAwaitIsOrdered) {
  int data = 0;
  bool ready = false;
  absl::Mutex mu;
  std::thread writer([&] {
    data = 5;
    absl::MutexLock lock(&mu);
    ready = true;
  });
  mu.LockWhen(absl::Condition(&ready));
  mu.Unlock();
  EXPECT_EQ(data, 5);
  writer.join();
}

}  // namespace
