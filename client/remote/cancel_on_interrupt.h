// Ctrl-C during a remote build: SIGINT cancels the job on the server before the
// command exits. The signal handler only writes a byte to a pipe; a thread of its own
// reads it and makes the RPC (no RPC, lock or allocation inside a signal handler).
#ifndef CMAPS_CLIENT_REMOTE_CANCEL_ON_INTERRUPT_H_
#define CMAPS_CLIENT_REMOTE_CANCEL_ON_INTERRUPT_H_

#include <signal.h>

#include <atomic>
#include <functional>
#include <thread>

namespace cmaps::cli::remote {

class CancelOnInterrupt {
 public:
  // From construction to destruction, the first SIGINT runs `on_interrupt` on the
  // helper thread (a second SIGINT kills the process as usual). When `on_interrupt`
  // has returned and the scope has not ended `give_up_seconds` later, `give_up` runs
  // (it should unblock the waiting command).
  CancelOnInterrupt(std::function<void()> on_interrupt, std::function<void()> give_up,
                    int give_up_seconds);
  ~CancelOnInterrupt();
  CancelOnInterrupt(const CancelOnInterrupt&) = delete;
  CancelOnInterrupt& operator=(const CancelOnInterrupt&) = delete;

  bool interrupted() const { return interrupted_.load(); }

 private:
  void Watch();

  std::function<void()> on_interrupt_;
  std::function<void()> give_up_;
  int give_up_seconds_;
  int pipe_[2] = {-1, -1};
  struct sigaction previous_ = {};
  std::atomic<bool> interrupted_{false};
  std::thread thread_;
};

}  // namespace cmaps::cli::remote

#endif  // CMAPS_CLIENT_REMOTE_CANCEL_ON_INTERRUPT_H_
