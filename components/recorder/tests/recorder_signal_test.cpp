// mav_recorder stopped by SIGTERM (the launcher's stop, `mav fly --record`) or SIGINT (Ctrl-C)
// reaches the component's stop(): exit status 0, the MCAP file closed with its summary and
// footer and every message readable, and stop()'s last log line written out.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <functional>
#include <string>
#include <thread>

#include "mav_mcap/reader.hpp"
#include "process.hpp"

namespace fs = std::filesystem;

namespace {

/// `command` in a process group of its own, its output into `log_path`.
pid_t start(const std::string& command, const std::string& log_path) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::setpgid(0, 0);
    const std::string full = "exec " + command + " >" + log_path + " 2>&1 </dev/null";
    ::execl("/bin/sh", "sh", "-c", full.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  return pid;
}

/// `command` in a process group of its own, stdout and stderr into a pipe whose read end is
/// returned in `read_fd`.
pid_t start_piped(const std::string& command, int& read_fd) {
  int fds[2];
  if (::pipe(fds) != 0) return -1;
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::setpgid(0, 0);
    ::close(fds[0]);
    ::dup2(fds[1], STDOUT_FILENO);
    ::dup2(fds[1], STDERR_FILENO);
    ::close(fds[1]);
    const std::string full = "exec " + command + " </dev/null";
    ::execl("/bin/sh", "sh", "-c", full.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  ::close(fds[1]);
  read_fd = fds[0];
  return pid;
}

bool wait_until(const std::function<bool()>& predicate, std::chrono::seconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!predicate()) {
    if (std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return true;
}

/// A recording made by a recorder that `signo` stops; `reader_gone`: its stdout and stderr are a
/// pipe whose reader has gone (a launcher killed by SIGKILL: the component learns of it by the
/// launcher's PR_SET_PDEATHSIG SIGTERM and then logs into the dead pipe).
void stop_and_check(int signo, const char* signal_name, bool reader_gone = false) {
  const fs::path dir = fs::temp_directory_path() / ("mav_recorder_signal_" + std::to_string(::getpid()) + "_" + signal_name +
                                                   (reader_gone ? "_no_reader" : ""));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string file = (dir / "rec.mcap").string(), log = (dir / "rec.log").string();
  const int domain = 1 + static_cast<int>(::getpid() % 229);
  // It records its own heartbeat (0.1 s): messages arrive without any other process.
  const std::string command = mav::test::bin_dir() + "/mav_recorder --domain " + std::to_string(domain) +
                              " --heartbeat-period 0.1 --out " + file;
  pid_t pid = -1;
  if (reader_gone) {
    int read_fd = -1;
    pid = start_piped(command, read_fd);
    ASSERT_GT(pid, 0);
    std::string said;
    char buf[256];
    while (said.find("recording to") == std::string::npos) {
      const ssize_t n = ::read(read_fd, buf, sizeof buf);
      if (n <= 0) break;
      said.append(buf, static_cast<std::size_t>(n));
    }
    ::close(read_fd);
    ASSERT_NE(said.find("recording to"), std::string::npos) << said;
  } else {
    pid = start(command, log);
  }
  ASSERT_GT(pid, 0);
  std::uintmax_t opened_size = 0;
  const bool recording = wait_until(
      [&] {
        if (!reader_gone && mav::test::slurp(log).find("recording to") == std::string::npos) return false;
        if (!fs::exists(file)) return false;
        if (opened_size == 0) opened_size = fs::file_size(file);
        return fs::file_size(file) > opened_size;  // a chunk with messages is on disk
      },
      std::chrono::seconds(30));
  ASSERT_EQ(::kill(pid, signo), 0);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  const std::string out = reader_gone ? std::string("(output into a pipe without reader)") : mav::test::slurp(log);
  ASSERT_TRUE(recording) << out;
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "status " << status << "\n" << out;
  if (!reader_gone) {
    EXPECT_NE(out.find(std::string("stopping on ") + signal_name), std::string::npos) << out;
    EXPECT_NE(out.find("recorded {"), std::string::npos) << out;  // stop() ran to its end
  }

  mav::mcap::Reader reader;
  reader.open(file);
  EXPECT_TRUE(reader.has_summary());  // closed, not cut: Footer and summary written
  EXPECT_TRUE(reader.open_issues().empty());
  const mav::mcap::ReadReport report = reader.read_all([](const mav::mcap::MessageView&) {});
  EXPECT_TRUE(report.ok());
  EXPECT_GT(report.messages, 0u);
  fs::remove_all(dir);
}

}  // namespace

TEST(RecorderSignals, SigtermClosesTheRecordingWithItsSummary) { stop_and_check(SIGTERM, "SIGTERM"); }

TEST(RecorderSignals, SigintClosesTheRecordingWithItsSummary) { stop_and_check(SIGINT, "SIGINT"); }

TEST(RecorderSignals, SigtermClosesTheRecordingWhenItsLogHasNoReader) {
  stop_and_check(SIGTERM, "SIGTERM", /*reader_gone=*/true);
}
