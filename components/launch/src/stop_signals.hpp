#pragma once
// SIGINT/SIGTERM turned into bytes on a pipe, so the supervisor's poll() loop sees them like
// any other event (the self-pipe trick) instead of doing work inside a signal handler.
#include <csignal>

namespace mav::launch::detail {

/// Installs the handlers (and ignores SIGPIPE) for its lifetime and restores the previous ones
/// after. Only one may exist at a time (a process has one set of handlers); a second one throws
/// std::logic_error.
class ScopedStopSignals {
 public:
  ScopedStopSignals();
  ~ScopedStopSignals();
  ScopedStopSignals(const ScopedStopSignals&) = delete;
  ScopedStopSignals& operator=(const ScopedStopSignals&) = delete;

  /// Readable (non-blocking) when a signal arrived; each byte is one signal number.
  int fd() const { return read_fd_; }
  /// The next signal number from fd(), or 0 when none is pending.
  int take() const;

 private:
  int read_fd_ = -1;
  struct sigaction old_int_ {};
  struct sigaction old_term_ {};
  struct sigaction old_pipe_ {};
};

}  // namespace mav::launch::detail
