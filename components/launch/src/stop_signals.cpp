#include "stop_signals.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <stdexcept>
#include <system_error>

namespace mav::launch::detail {

namespace {

// The write end of the self-pipe. A signal handler gets no user argument, so the one thing it
// needs has to live at namespace scope; it is set only while a ScopedStopSignals exists.
volatile std::sig_atomic_t g_signal_write_fd = -1;

extern "C" void on_stop_signal(int signo) {
  const int saved = errno;
  const unsigned char byte = static_cast<unsigned char>(signo);
  const int fd = g_signal_write_fd;
  if (fd >= 0) {
    [[maybe_unused]] const ssize_t n = ::write(fd, &byte, 1);  // full pipe: the stop is pending anyway
  }
  errno = saved;
}

}  // namespace

ScopedStopSignals::ScopedStopSignals() {
  if (g_signal_write_fd >= 0) throw std::logic_error("mav_launch: stop signals are already handled");
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC | O_NONBLOCK) != 0) throw std::system_error(errno, std::generic_category(), "pipe2");
  read_fd_ = fds[0];
  g_signal_write_fd = fds[1];

  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;
  ::sigaction(SIGINT, &sa, &old_int_);
  ::sigaction(SIGTERM, &sa, &old_term_);
  // A stdout with no reader (`mav launch ... | tee`, tee ended by the same Ctrl-C) must not kill
  // the supervisor in the middle of a stop, orphaning its children: the line is dropped instead
  // (write_all gives up on EPIPE). Children get the default back before exec.
  struct sigaction ignore {};
  ignore.sa_handler = SIG_IGN;
  sigemptyset(&ignore.sa_mask);
  ::sigaction(SIGPIPE, &ignore, &old_pipe_);
}

ScopedStopSignals::~ScopedStopSignals() {
  ::sigaction(SIGINT, &old_int_, nullptr);
  ::sigaction(SIGTERM, &old_term_, nullptr);
  ::sigaction(SIGPIPE, &old_pipe_, nullptr);
  const int write_fd = g_signal_write_fd;
  g_signal_write_fd = -1;
  ::close(write_fd);
  ::close(read_fd_);
}

int ScopedStopSignals::take() const {
  unsigned char byte = 0;
  return ::read(read_fd_, &byte, 1) == 1 ? byte : 0;
}

}  // namespace mav::launch::detail
