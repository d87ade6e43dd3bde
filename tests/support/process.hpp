#pragma once
// Test support: run the project's executables as child processes and capture what they print.
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace mav::test {

/// build/bin, from the MAV_BIN_DIR that mav_add_test sets.
inline std::string bin_dir() {
  const char* d = std::getenv("MAV_BIN_DIR");
  return d ? d : "build/bin";
}

struct RunResult {
  int exit_code = -1;
  std::string out;
  std::string err;
  std::vector<std::string> err_lines() const {
    std::vector<std::string> lines;
    std::istringstream s(err);
    for (std::string l; std::getline(s, l);) {
      if (!l.empty()) lines.push_back(l);
    }
    return lines;
  }
};

inline std::string slurp(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

/// Runs `command` through /bin/sh, waits for it, and returns its exit code and output.
inline RunResult run_command(const std::string& command) {
  static int counter = 0;
  const std::string base = "/tmp/mav_test_" + std::to_string(::getpid()) + "_" + std::to_string(counter++);
  const int status = std::system((command + " >" + base + ".out 2>" + base + ".err </dev/null").c_str());
  RunResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(base + ".out");
  r.err = slurp(base + ".err");
  std::remove((base + ".out").c_str());
  std::remove((base + ".err").c_str());
  return r;
}

}  // namespace mav::test

#include <signal.h>

namespace mav::test {

/// A child process started with /bin/sh -c, its output to `log_path`; stopped by SIGTERM.
class ChildProcess {
 public:
  ChildProcess(const std::string& command, const std::string& log_path) {
    const pid_t test_pid = ::getpid();
    pid_ = ::fork();
    if (pid_ == 0) {
      ::setpgid(0, 0);
      // A test that dies without its destructors (a crash, a sanitizer's abort) must not leave
      // its components running for the next tests: SIGTERM when the test process goes (kept
      // across the exec below). The parent may already be gone by now: then stop at once.
      ::prctl(PR_SET_PDEATHSIG, SIGTERM);
      if (::getppid() != test_pid) ::_exit(127);
      const std::string full = "exec " + command + " >" + log_path + " 2>&1 </dev/null";
      ::execl("/bin/sh", "sh", "-c", full.c_str(), static_cast<char*>(nullptr));
      ::_exit(127);
    }
  }
  ~ChildProcess() { stop(); }
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  /// True once the child has exited on its own (it is reaped; stop() then returns its code).
  bool finished() {
    if (pid_ <= 0) return true;
    int status = 0;
    if (::waitpid(pid_, &status, WNOHANG) != pid_) return false;
    pid_ = -1;
    exit_code_ = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return true;
  }

  /// SIGTERM to the child's process group, then its exit code (-1 if killed by a signal).
  int stop() {
    if (pid_ <= 0) return exit_code_;
    ::kill(-pid_, SIGTERM);
    int status = 0;
    ::waitpid(pid_, &status, 0);
    pid_ = -1;
    exit_code_ = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return exit_code_;
  }

 private:
  pid_t pid_ = -1;
  int exit_code_ = -1;
};

}  // namespace mav::test
