#include "remote/cancel_on_interrupt.h"

#include <errno.h>
#include <fcntl.h>
#include <poll.h>
#include <unistd.h>

namespace cmaps::cli::remote {
namespace {

constexpr char kInterrupt = 'i';
constexpr char kQuit = 'q';

// The write end of the active CancelOnInterrupt's pipe (one at a time per process).
volatile sig_atomic_t g_interrupt_fd = -1;

void OnSigint(int) {
  const int saved_errno = errno;
  const int fd = g_interrupt_fd;
  if (fd >= 0) {
    const char byte = kInterrupt;
    [[maybe_unused]] const ssize_t written = write(fd, &byte, 1);
  }
  // A second Ctrl-C ends the process at once, as without this class.
  signal(SIGINT, SIG_DFL);
  errno = saved_errno;
}

// The next byte from `fd`, or 0 after `timeout_ms` (-1: no timeout) or an error.
char ReadByte(int fd, int timeout_ms) {
  pollfd wait = {fd, POLLIN, 0};
  int ready;
  do {
    ready = poll(&wait, 1, timeout_ms);
  } while (ready < 0 && errno == EINTR);
  if (ready <= 0) return 0;
  char byte = 0;
  ssize_t got;
  do {
    got = read(fd, &byte, 1);
  } while (got < 0 && errno == EINTR);
  return got == 1 ? byte : kQuit;
}

}  // namespace

CancelOnInterrupt::CancelOnInterrupt(std::function<void()> on_interrupt,
                                     std::function<void()> give_up, int give_up_seconds)
    : on_interrupt_(std::move(on_interrupt)),
      give_up_(std::move(give_up)),
      give_up_seconds_(give_up_seconds) {
  if (pipe2(pipe_, O_CLOEXEC) != 0) return;  // no pipe: Ctrl-C keeps its default
  thread_ = std::thread([this] { Watch(); });
  g_interrupt_fd = pipe_[1];
  struct sigaction action = {};
  action.sa_handler = &OnSigint;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESTART;
  sigaction(SIGINT, &action, &previous_);
}

CancelOnInterrupt::~CancelOnInterrupt() {
  if (pipe_[0] < 0) return;
  sigaction(SIGINT, &previous_, nullptr);
  g_interrupt_fd = -1;
  const char byte = kQuit;
  [[maybe_unused]] const ssize_t written = write(pipe_[1], &byte, 1);
  thread_.join();
  close(pipe_[0]);
  close(pipe_[1]);
}

void CancelOnInterrupt::Watch() {
  if (ReadByte(pipe_[0], -1) != kInterrupt) return;
  interrupted_ = true;
  on_interrupt_();
  if (ReadByte(pipe_[0], give_up_seconds_ * 1000) == 0) {
    give_up_();
    ReadByte(pipe_[0], -1);  // until the scope ends
  }
}

}  // namespace cmaps::cli::remote
