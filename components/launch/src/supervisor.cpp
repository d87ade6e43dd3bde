#include "mav_launch/supervisor.hpp"

#include "child_process.hpp"
#include "mav_launch/line_buffer.hpp"
#include "stop_signals.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <system_error>

namespace mav::launch {

namespace {

using Clock = std::chrono::steady_clock;

/// Upper bound of one poll() wait: exits are noticed by waitpid at least this often even if a
/// child's pipes stay open (a grandchild holding them, or a child that closed its stdout).
constexpr std::chrono::milliseconds kMaxPollWait{100};

std::string format_seconds(double s) {
  std::ostringstream out;
  out << s;
  return out.str();
}

std::string describe_status(int status) {
  if (WIFEXITED(status)) return "exited with status " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status)) return "killed by signal " + std::to_string(WTERMSIG(status));
  return "ended (status " + std::to_string(status) + ")";
}

const char* signal_name(int signo) { return signo == SIGINT ? "SIGINT" : signo == SIGTERM ? "SIGTERM" : "a signal"; }

void write_all(int fd, std::string_view text) {
  while (!text.empty()) {
    const ssize_t n = ::write(fd, text.data(), text.size());
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return;  // stdout gone: nothing sensible left to do with the line
    text.remove_prefix(static_cast<std::size_t>(n));
  }
}

void close_fd(int& fd) {
  if (fd >= 0) ::close(fd);
  fd = -1;
}

/// One supervised process across its restarts.
struct Slot {
  ProcessSpec spec;
  ProcessResult result;
  pid_t pid = -1;
  int out_fd = -1;
  int err_fd = -1;
  LineBuffer out, err;
  std::optional<Clock::time_point> restart_at;  ///< pending restart
  bool sigterm_sent = false;
  std::optional<Clock::time_point> kill_at;  ///< end of this child's grace period during a stop

  bool running() const { return pid > 0; }
};

}  // namespace

struct Supervisor::Impl {
  SupervisorOptions options;
  LineSink sink;
  std::vector<Slot> slots;
  std::vector<ProcessResult> results;
  int wake_fds[2] = {-1, -1};  ///< request_stop() writes a byte here
  std::atomic<bool> stop_requested{false};
  bool ran = false;
  std::mutex injections_mutex;
  std::vector<std::pair<std::string, int>> injections;  ///< (process name, signal) not yet sent

  bool stopping = false;
  std::vector<std::size_t> stop_queue;           ///< slots still to get their SIGTERM, next first
  std::optional<std::size_t> stopping_now;       ///< the slot that got the latest SIGTERM
  std::optional<Clock::time_point> next_term_at;  ///< when the next SIGTERM goes out even so
  bool kill_sent = false;                         ///< a second signal: everything SIGKILLed

  void log(const std::string& line) { sink("[launch] " + line); }

  void emit(const Slot& s, std::string_view line) {
    std::string out;
    out.reserve(s.spec.name.size() + 3 + line.size());
    out.append("[").append(s.spec.name).append("] ").append(line);
    sink(out);
  }

  void start(Slot& s) {
    s.restart_at.reset();
    s.sigterm_sent = false;
    s.kill_at.reset();
    try {
      const detail::Child c = detail::spawn_child(s.spec);
      s.pid = c.pid;
      s.out_fd = c.out_fd;
      s.err_fd = c.err_fd;
      ++s.result.starts;
      log("started " + s.spec.name + " (pid " + std::to_string(c.pid) + ")");
    } catch (const std::exception& e) {
      log(s.spec.name + " failed to start: " + e.what());
      after_exit(s, "failed to start", true);
    }
  }

  /// Reads what is there without blocking and emits the completed lines; closes the fd at end
  /// of file.
  void pump(Slot& s, int& fd, LineBuffer& buffer) {
    char buf[65536];
    while (fd >= 0) {
      const ssize_t n = ::read(fd, buf, sizeof buf);
      if (n > 0) {
        buffer.append(std::string_view(buf, static_cast<std::size_t>(n)), [&](std::string_view l) { emit(s, l); });
        if (static_cast<std::size_t>(n) < sizeof buf) return;  // likely drained; poll says when there is more
      } else if (n < 0 && errno == EINTR) {
        continue;
      } else if (n < 0 && errno == EAGAIN) {
        return;
      } else {
        close_fd(fd);
      }
    }
  }

  /// The child is reaped: print what it left in the pipes, then decide about a restart.
  void on_reaped(Slot& s, int status) {
    s.pid = -1;
    pump(s, s.out_fd, s.out);
    pump(s, s.err_fd, s.err);
    close_fd(s.out_fd);
    close_fd(s.err_fd);
    const auto emit_line = [&](std::string_view l) { emit(s, l); };
    s.out.flush(emit_line);
    s.err.flush(emit_line);

    const std::string what = describe_status(status);
    if (stopping) {
      const bool by_sigterm = WIFSIGNALED(status) && WTERMSIG(status) == SIGTERM && s.sigterm_sent;
      const bool exited_ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
      s.result.last_exit = what;
      s.result.clean = (exited_ok || by_sigterm) && !s.result.killed;
      log(s.spec.name + " stopped (" + what + ")");
      return;
    }
    after_exit(s, what, !(WIFEXITED(status) && WEXITSTATUS(status) == 0));
  }

  /// A run of the process ended on its own (or never began): apply the restart policy.
  void after_exit(Slot& s, const std::string& what, bool failed) {
    s.result.last_exit = what;
    const RestartSpec& r = s.spec.restart;
    const bool wanted = r.policy == RestartPolicy::always || (r.policy == RestartPolicy::on_failure && failed);
    s.result.clean = !failed;  // stays so when a pending restart is cancelled by a stop
    if (stopping) return;
    if (!wanted) {
      s.result.gave_up = true;
      log(s.spec.name + " " + what + ", not restarted (restart: " + std::string(to_string(r.policy)) + ")");
      return;
    }
    if (s.result.restarts >= r.max_restarts) {
      s.result.gave_up = true;
      log(s.spec.name + " " + what + ", giving up after " + std::to_string(s.result.restarts) + " restarts");
      return;
    }
    const double delay = std::min(r.backoff_s * std::pow(2.0, s.result.restarts), r.backoff_max_s);
    ++s.result.restarts;
    s.restart_at = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(delay));
    log(s.spec.name + " " + what + ", restart " + std::to_string(s.result.restarts) + "/" +
        std::to_string(r.max_restarts) + " in " + format_seconds(delay) + " s");
  }

  void signal_group(Slot& s, int signo) {
    if (!s.running()) return;
    if (::kill(-s.pid, signo) != 0) ::kill(s.pid, signo);  // group gone already: the leader alone
  }

  /// Children are stopped one at a time, the last started first. All at once, every DDS
  /// participant removes its dying peers while it tears itself down on two busy cores, and
  /// Fast DDS 2.9 then sometimes aborts in its participant-lease timer
  /// (PDP::check_remote_participant_liveliness runs on a proxy its removal just cleared).
  void begin_stop(const std::string& reason) {
    if (stopping) return;
    stopping = true;
    log("stopping: " + reason);
    stop_queue.clear();
    for (std::size_t i = slots.size(); i-- > 0;) {
      slots[i].restart_at.reset();  // a pending restart will not happen; its last run decides `clean`
      if (slots[i].running()) stop_queue.push_back(i);
    }
    if (!stop_queue.empty()) {
      log("stopping " + std::to_string(stop_queue.size()) + " process(es) one at a time, last started first (each " +
          format_seconds(options.grace_s) + " s from SIGTERM to SIGKILL)");
    }
    signal_next_in_queue(Clock::now());
  }

  /// SIGTERM to the next child of the stop that still runs.
  void signal_next_in_queue(Clock::time_point now) {
    stopping_now.reset();
    next_term_at.reset();
    while (!stop_queue.empty()) {
      Slot& s = slots[stop_queue.front()];
      const std::size_t index = stop_queue.front();
      stop_queue.erase(stop_queue.begin());
      if (!s.running()) continue;
      s.sigterm_sent = true;
      s.kill_at = now + seconds(options.grace_s);
      signal_group(s, SIGTERM);
      stopping_now = index;
      next_term_at = now + seconds(options.stop_step_s);
      return;
    }
  }

  /// During a stop: the next SIGTERM once the previous child ended or its step is over, and
  /// SIGKILL for a child past its grace period.
  void advance_stop(Clock::time_point now) {
    if (kill_sent) return;
    for (auto& s : slots) {
      if (s.running() && s.kill_at && now >= *s.kill_at && !s.result.killed) {
        log(s.spec.name + " did not stop within " + format_seconds(options.grace_s) + " s, sending SIGKILL");
        s.result.killed = true;
        signal_group(s, SIGKILL);
      }
    }
    const bool previous_done = !stopping_now || !slots[*stopping_now].running();
    if (previous_done || (next_term_at && now >= *next_term_at)) signal_next_in_queue(now);
  }

  static Clock::duration seconds(double s) {
    return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
  }

  void kill_remaining(const std::string& why) {
    kill_sent = true;
    stop_queue.clear();
    for (auto& s : slots) {
      if (!s.running()) continue;
      log(s.spec.name + " " + why + ", sending SIGKILL");
      s.result.killed = true;
      signal_group(s, SIGKILL);
    }
  }

  void reap_all() {
    for (auto& s : slots) {
      if (!s.running()) continue;
      int status = 0;
      pid_t r;
      do {
        r = ::waitpid(s.pid, &status, WNOHANG);
      } while (r < 0 && errno == EINTR);
      if (r == s.pid) on_reaped(s, status);
      if (r < 0 && errno == ECHILD) {  // reaped by someone else: nothing more to learn
        s.pid = -1;
        close_fd(s.out_fd);
        close_fd(s.err_fd);
        after_exit(s, "ended (status unknown)", true);
      }
    }
  }

  void send_injections() {
    std::vector<std::pair<std::string, int>> due;
    {
      std::lock_guard<std::mutex> lock(injections_mutex);
      due.swap(injections);
    }
    for (const auto& [name, signo] : due) {
      if (stopping) {
        log("fault: " + std::string(::strsignal(signo)) + " to " + name + " not sent (stopping)");
        continue;
      }
      bool sent = false;
      for (auto& s : slots) {
        if (s.spec.name != name || !s.running()) continue;
        log("fault: sending signal " + std::to_string(signo) + " (" + ::strsignal(signo) + ") to " + name + " (pid " +
            std::to_string(s.pid) + ")");
        signal_group(s, signo);
        sent = true;
      }
      if (!sent) log("fault: signal " + std::to_string(signo) + " to " + name + " not sent: no such process running");
    }
  }

  bool anything_left() const {
    return std::any_of(slots.begin(), slots.end(), [](const Slot& s) { return s.running() || s.restart_at; });
  }

  /// How long poll() may sleep before something is due.
  int poll_timeout_ms(Clock::time_point start) const {
    const Clock::time_point now = Clock::now();
    Clock::time_point until = now + kMaxPollWait;
    for (const auto& s : slots) {
      if (s.restart_at) until = std::min(until, *s.restart_at);
    }
    if (options.duration_s && !stopping) {
      until = std::min(until, start + std::chrono::duration_cast<Clock::duration>(
                                          std::chrono::duration<double>(*options.duration_s)));
    }
    if (stopping && !kill_sent) {
      if (next_term_at) until = std::min(until, *next_term_at);
      for (const auto& s : slots) {
        if (s.running() && s.kill_at && !s.result.killed) until = std::min(until, *s.kill_at);
      }
    }
    const auto ms = std::chrono::ceil<std::chrono::milliseconds>(until - now).count();
    return static_cast<int>(std::max<long long>(ms, 0));
  }

  int run() {
    if (ran) throw std::logic_error("mav_launch: Supervisor::run() called twice");
    ran = true;
    std::optional<detail::ScopedStopSignals> signals;
    if (options.handle_signals) signals.emplace();

    const Clock::time_point start = Clock::now();
    if (stop_requested) begin_stop("stop requested");
    for (auto& s : slots) {
      if (!stopping) this->start(s);
    }

    while (stopping ? std::any_of(slots.begin(), slots.end(), [](const Slot& s) { return s.running(); })
                    : anything_left()) {
      const Clock::time_point now = Clock::now();
      if (!stopping && options.duration_s &&
          now - start >= std::chrono::duration<double>(*options.duration_s)) {
        begin_stop("duration of " + format_seconds(*options.duration_s) + " s elapsed");
      }
      if (stopping) advance_stop(now);
      for (auto& s : slots) {
        if (s.restart_at && now >= *s.restart_at) this->start(s);
      }

      std::vector<pollfd> fds{{wake_fds[0], POLLIN, 0}};
      if (signals) fds.push_back({signals->fd(), POLLIN, 0});
      for (const auto& s : slots) {
        if (s.out_fd >= 0) fds.push_back({s.out_fd, POLLIN, 0});
        if (s.err_fd >= 0) fds.push_back({s.err_fd, POLLIN, 0});
      }
      if (::poll(fds.data(), fds.size(), poll_timeout_ms(start)) < 0 && errno != EINTR) {
        throw std::system_error(errno, std::generic_category(), "poll");
      }

      if (fds[0].revents != 0) {
        char drain[64];
        while (::read(wake_fds[0], drain, sizeof drain) > 0) {
        }
        send_injections();
        if (stop_requested) begin_stop("stop requested");
      }
      if (signals) {
        while (const int signo = signals->take()) {
          if (stopping && !kill_sent) {
            kill_remaining(std::string("still running at a second ") + signal_name(signo));
          } else {
            begin_stop(std::string("received ") + signal_name(signo));
          }
        }
      }
      for (auto& s : slots) {
        pump(s, s.out_fd, s.out);
        pump(s, s.err_fd, s.err);
      }
      reap_all();
    }
    if (!stopping) log("no process left to run");

    results.clear();
    for (const auto& s : slots) results.push_back(s.result);
    const bool all_clean = std::all_of(results.begin(), results.end(), [](const ProcessResult& r) { return r.clean; });
    log(all_clean ? "all processes ended cleanly" : "done; some processes did not end cleanly");
    return all_clean ? 0 : 1;
  }
};

Supervisor::Supervisor(std::vector<ProcessSpec> processes, SupervisorOptions options, LineSink sink)
    : impl_(std::make_unique<Impl>()) {
  impl_->options = options;
  impl_->sink = sink ? std::move(sink) : LineSink([](std::string_view line) {
    std::string text(line);
    text.push_back('\n');
    write_all(STDOUT_FILENO, text);
  });
  for (auto& p : processes) {
    Slot s;
    s.result.name = p.name;
    s.spec = std::move(p);
    impl_->slots.push_back(std::move(s));
  }
  if (::pipe2(impl_->wake_fds, O_CLOEXEC | O_NONBLOCK) != 0) {
    throw std::system_error(errno, std::generic_category(), "pipe2");
  }
}

Supervisor::~Supervisor() {
  // run() always reaps before returning; this only guards against an exception inside it.
  for (auto& s : impl_->slots) {
    if (s.running()) {
      impl_->signal_group(s, SIGKILL);
      ::waitpid(s.pid, nullptr, 0);
    }
    close_fd(s.out_fd);
    close_fd(s.err_fd);
  }
  close_fd(impl_->wake_fds[0]);
  close_fd(impl_->wake_fds[1]);
}

int Supervisor::run() { return impl_->run(); }

void Supervisor::request_stop() {
  impl_->stop_requested = true;
  const char byte = 1;
  [[maybe_unused]] const ssize_t n = ::write(impl_->wake_fds[1], &byte, 1);
}

void Supervisor::inject_signal(const std::string& name, int signo) {
  {
    std::lock_guard<std::mutex> lock(impl_->injections_mutex);
    impl_->injections.emplace_back(name, signo);
  }
  const char byte = 1;
  [[maybe_unused]] const ssize_t n = ::write(impl_->wake_fds[1], &byte, 1);
}

const std::vector<ProcessResult>& Supervisor::results() const { return impl_->results; }

}  // namespace mav::launch
