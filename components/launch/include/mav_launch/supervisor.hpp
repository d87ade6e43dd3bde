#pragma once
// Runs a set of child processes: prefixes their output, restarts them by policy, stops them.
//
// One poll() loop over every child's stdout/stderr pipe, a wake pipe for stop requests and a
// self-pipe for SIGINT/SIGTERM; exits are found with waitpid(WNOHANG) per child (never
// waitpid(-1), so children the caller started itself are left alone).
#include "mav_launch/process_spec.hpp"

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace mav::launch {

struct SupervisorOptions {
  /// On stop, how long children get between SIGTERM and SIGKILL.
  double grace_s = 5.0;
  /// On stop, children get SIGTERM one at a time, the last started first; the next one gets it
  /// when the previous ended, or after this long if it has not.
  double stop_step_s = 1.0;
  /// Stop by itself after this long (tests, demos); none means until a stop request.
  std::optional<double> duration_s;
  /// Turn SIGINT/SIGTERM into a stop while run() executes (a second one: SIGKILL at once), and
  /// ignore SIGPIPE meanwhile (a stdout without reader drops lines, it does not end the stop).
  /// Off for supervisors embedded in tests or in other programs that own their signals.
  bool handle_signals = true;
};

/// How one process fared, available after run().
struct ProcessResult {
  std::string name;
  int starts = 0;         ///< successful starts, the first one included
  int restarts = 0;       ///< restarts scheduled by the policy
  bool gave_up = false;   ///< exited and the policy allowed no (further) restart
  bool killed = false;    ///< needed SIGKILL after the grace period
  bool clean = false;     ///< ended with status 0, or by the SIGTERM of a stop
  std::string last_exit;  ///< "exited with status 1", "killed by signal 9", or "" if never ended
};

class Supervisor {
 public:
  /// Receives every output line, already prefixed ("[sensors] ..." or "[launch] ...").
  using LineSink = std::function<void(std::string_view line)>;

  /// An empty `sink` writes each line to stdout with a single write(), so lines stay whole
  /// even when other processes share the terminal.
  explicit Supervisor(std::vector<ProcessSpec> processes, SupervisorOptions options = {}, LineSink sink = {});
  ~Supervisor();
  Supervisor(const Supervisor&) = delete;
  Supervisor& operator=(const Supervisor&) = delete;

  /// Starts every process and supervises until a stop (request_stop, signal, duration) or
  /// until no process is left to run; then stops and reaps all of them. Returns 0 when every
  /// process ended cleanly, 1 otherwise (one gave up, crashed on stop, or needed SIGKILL).
  /// Call once.
  int run();

  /// Asks run() to stop; safe from any thread and from a signal handler.
  void request_stop();

  /// Sends `signo` to the process group of every running process named `name` (a fault
  /// injection: SIGKILL, SIGSTOP, SIGCONT), from run()'s thread at its next wake-up, with a
  /// "[launch] fault:" line in the log. What follows is the ordinary policy: a killed process is
  /// restarted as if it had crashed. Safe from any thread; ignored once a stop has begun or
  /// when no process of that name runs (logged).
  void inject_signal(const std::string& name, int signo);

  /// Per process, in the order given; filled by run().
  const std::vector<ProcessResult>& results() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mav::launch
