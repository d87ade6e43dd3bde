#pragma once
// Runs a Supervisor on a thread and collects its lines, with waits that give up after a timeout.
#include "mav_launch/supervisor.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <condition_variable>
#include <mutex>
#include <regex>
#include <thread>

namespace mav::launch::testing {

inline ProcessSpec child_spec(const std::string& name, std::vector<std::string> args, RestartSpec restart = {}) {
  std::vector<std::string> argv{MAV_LAUNCH_TEST_CHILD};
  argv.insert(argv.end(), args.begin(), args.end());
  return ProcessSpec{name, std::move(argv), {}, restart, ""};
}

class SupervisorHarness {
 public:
  SupervisorHarness(std::vector<ProcessSpec> processes, SupervisorOptions options)
      : supervisor_(std::move(processes), options, [this](std::string_view line) {
          std::lock_guard<std::mutex> lock(mutex_);
          lines_.emplace_back(line);
          changed_.notify_all();
        }) {
    thread_ = std::thread([this] {
      const int rc = supervisor_.run();
      std::lock_guard<std::mutex> lock(mutex_);
      rc_ = rc;
      done_ = true;
      changed_.notify_all();
    });
  }
  ~SupervisorHarness() {
    if (thread_.joinable()) {
      supervisor_.request_stop();
      thread_.join();
    }
  }

  /// True once a line containing `text` was printed (within `timeout_s`).
  bool wait_for(const std::string& text, double timeout_s = 3.0) {
    std::unique_lock<std::mutex> lock(mutex_);
    return changed_.wait_for(lock, std::chrono::duration<double>(timeout_s), [&] { return contains(text); });
  }

  /// run()'s status once it returned by itself (within `timeout_s`), else -1.
  int wait_done(double timeout_s = 3.0) {
    std::unique_lock<std::mutex> lock(mutex_);
    if (!changed_.wait_for(lock, std::chrono::duration<double>(timeout_s), [&] { return done_; })) return -1;
    lock.unlock();
    thread_.join();
    return rc_;
  }

  int stop() {
    supervisor_.request_stop();
    thread_.join();
    return rc_;
  }

  std::vector<std::string> lines() {
    std::lock_guard<std::mutex> lock(mutex_);
    return lines_;
  }

  std::size_t count(const std::string& text) {
    std::size_t n = 0;
    for (const auto& l : lines()) n += l.find(text) != std::string::npos ? 1 : 0;
    return n;
  }

  /// The pid of the last start of `name`, from "[launch] started <name> (pid N)".
  pid_t pid_of(const std::string& name) {
    const std::regex re("^\\[launch\\] started " + name + " \\(pid ([0-9]+)\\)$");
    pid_t pid = -1;
    std::smatch m;
    for (const auto& l : lines()) {
      if (std::regex_match(l, m, re)) pid = static_cast<pid_t>(std::stol(m[1]));
    }
    return pid;
  }

  /// All lines, for failure messages.
  std::string dump() {
    std::string out;
    for (const auto& l : lines()) out += l + "\n";
    return out;
  }

  const Supervisor& supervisor() const { return supervisor_; }
  Supervisor& supervisor_mut() { return supervisor_; }

 private:
  bool contains(const std::string& text) const {
    for (const auto& l : lines_) {
      if (l.find(text) != std::string::npos) return true;
    }
    return false;
  }

  std::mutex mutex_;
  std::condition_variable changed_;
  std::vector<std::string> lines_;
  int rc_ = -1;
  bool done_ = false;
  Supervisor supervisor_;
  std::thread thread_;
};

}  // namespace mav::launch::testing
