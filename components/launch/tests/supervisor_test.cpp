// The supervisor against a real child program (launch_test_child): output, restarts, stop.
#include "mav_launch/supervisor.hpp"

#include "supervisor_harness.hpp"
#include "temp_tree.hpp"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <string>
#include <thread>
#include <vector>

using mav::launch::RestartPolicy;
using mav::launch::RestartSpec;
using mav::launch::SupervisorOptions;
using mav::launch::testing::child_spec;
using mav::launch::testing::SupervisorHarness;
using mav::launch::testing::TempTree;

namespace {

using Clock = std::chrono::steady_clock;

SupervisorOptions quiet(double grace_s = 2.0) {
  SupervisorOptions o;
  o.grace_s = grace_s;
  o.handle_signals = false;
  return o;
}

RestartSpec on_failure(int max_restarts, double backoff_s, double backoff_max_s = 8.0) {
  return RestartSpec{RestartPolicy::on_failure, max_restarts, backoff_s, backoff_max_s};
}

/// Gone for good: no such process (reaped), as the supervisor must leave it.
bool is_gone(pid_t pid) { return pid > 0 && ::kill(pid, 0) != 0 && errno == ESRCH; }

TEST(Supervisor, PrefixesLinesOfTwoChildrenAndStopsThemCleanly) {
  SupervisorHarness h({child_spec("alpha", {"--lines", "3"}), child_spec("beta", {"--lines", "2"})}, quiet());
  ASSERT_TRUE(h.wait_for("[alpha] ready")) << h.dump();
  ASSERT_TRUE(h.wait_for("[beta] ready")) << h.dump();
  const pid_t alpha = h.pid_of("alpha"), beta = h.pid_of("beta");
  EXPECT_GT(alpha, 0);
  EXPECT_GT(beta, 0);
  EXPECT_EQ(h.count("[alpha] line 2"), 1u);
  EXPECT_TRUE(h.wait_for("[alpha] err 2")) << h.dump();  // stderr too (its own pipe, so no ordering)
  EXPECT_EQ(h.count("[beta] line 1"), 1u);
  EXPECT_EQ(h.count("[beta] line 2"), 0u);

  EXPECT_EQ(h.stop(), 0) << h.dump();
  EXPECT_EQ(h.count("[alpha] got SIGTERM"), 1u) << h.dump();
  EXPECT_EQ(h.count("[beta] got SIGTERM"), 1u);
  EXPECT_EQ(h.count("[launch] alpha stopped (exited with status 0)"), 1u) << h.dump();
  EXPECT_TRUE(is_gone(alpha));
  EXPECT_TRUE(is_gone(beta));
  for (const auto& r : h.supervisor().results()) {
    EXPECT_TRUE(r.clean) << r.name;
    EXPECT_EQ(r.starts, 1);
    EXPECT_EQ(r.restarts, 0);
  }
  // Every line is whole and prefixed.
  for (const auto& l : h.lines()) EXPECT_EQ(l.front(), '[') << l;
}

/// Index of the first line containing `text`, or the number of lines if none does.
std::size_t first_line_with(const std::vector<std::string>& lines, const std::string& text) {
  for (std::size_t i = 0; i < lines.size(); ++i) {
    if (lines[i].find(text) != std::string::npos) return i;
  }
  return lines.size();
}

TEST(Supervisor, StopsChildrenOneAtATimeLastStartedFirst) {
  SupervisorHarness h({child_spec("first", {}), child_spec("second", {}), child_spec("third", {})}, quiet());
  for (const char* name : {"[first] ready", "[second] ready", "[third] ready"}) ASSERT_TRUE(h.wait_for(name)) << h.dump();
  EXPECT_EQ(h.stop(), 0) << h.dump();
  const auto lines = h.lines();
  const std::size_t third_gone = first_line_with(lines, "[launch] third stopped (exited with status 0)");
  const std::size_t second_term = first_line_with(lines, "[second] got SIGTERM");
  const std::size_t second_gone = first_line_with(lines, "[launch] second stopped (exited with status 0)");
  const std::size_t first_term = first_line_with(lines, "[first] got SIGTERM");
  const std::size_t first_gone = first_line_with(lines, "[launch] first stopped (exited with status 0)");
  ASSERT_LT(first_gone, lines.size()) << h.dump();
  EXPECT_LT(third_gone, second_term) << h.dump();  // the next SIGTERM only after the previous child ended
  EXPECT_LT(second_gone, first_term) << h.dump();
  EXPECT_EQ(h.count("stopping 3 process(es) one at a time, last started first"), 1u) << h.dump();
}

TEST(Supervisor, AStubbornChildDelaysTheNextSigtermByOneStepOnly) {
  SupervisorOptions o = quiet(1.0);
  o.stop_step_s = 0.2;
  SupervisorHarness h({child_spec("polite", {}), child_spec("stubborn", {"--ignore-term"})}, o);
  ASSERT_TRUE(h.wait_for("[stubborn] ready")) << h.dump();
  ASSERT_TRUE(h.wait_for("[polite] ready")) << h.dump();
  EXPECT_EQ(h.stop(), 1) << h.dump();
  // polite got its SIGTERM one step after stubborn's, not after stubborn's grace period.
  const auto lines = h.lines();
  const std::size_t polite_gone = first_line_with(lines, "[launch] polite stopped (exited with status 0)");
  const std::size_t stubborn_killed = first_line_with(lines, "[launch] stubborn did not stop within 1 s, sending SIGKILL");
  ASSERT_LT(stubborn_killed, lines.size()) << h.dump();
  EXPECT_LT(polite_gone, stubborn_killed) << h.dump();
  EXPECT_TRUE(h.supervisor().results()[1].killed);
  EXPECT_TRUE(h.supervisor().results()[0].clean);
}

TEST(Supervisor, RestartsACrashingChildWithDoublingBackoff) {
  TempTree tree;
  const std::string counter = (tree.root() / "runs").string();
  const auto t0 = Clock::now();
  SupervisorHarness h({child_spec("crashy", {"--crash-first", "2", "--counter", counter}, on_failure(5, 0.1)),
                       child_spec("steady", {})},
                      quiet());
  ASSERT_TRUE(h.wait_for("[crashy] ready")) << h.dump();
  const double took = std::chrono::duration<double>(Clock::now() - t0).count();
  EXPECT_GE(took, 0.3);  // 0.1 s + 0.2 s of back-off
  EXPECT_EQ(h.count("[crashy] crashing on run 1"), 1u);
  EXPECT_EQ(h.count("[launch] crashy exited with status 1, restart 1/5 in 0.1 s"), 1u) << h.dump();
  EXPECT_EQ(h.count("[launch] crashy exited with status 1, restart 2/5 in 0.2 s"), 1u) << h.dump();
  EXPECT_EQ(h.count("[launch] started steady"), 1u);  // the other one was left alone

  EXPECT_EQ(h.stop(), 0) << h.dump();
  const auto& results = h.supervisor().results();
  ASSERT_EQ(results.size(), 2u);
  EXPECT_EQ(results[0].name, "crashy");
  EXPECT_EQ(results[0].starts, 3);
  EXPECT_EQ(results[0].restarts, 2);
  EXPECT_TRUE(results[0].clean);
  EXPECT_FALSE(results[0].gave_up);
}

TEST(Supervisor, AnInjectedKillIsRestartedByPolicyAndAStopIsResumed) {
  SupervisorHarness h({child_spec("victim", {}, on_failure(3, 0.05)), child_spec("bystander", {})}, quiet());
  ASSERT_TRUE(h.wait_for("[victim] ready")) << h.dump();
  ASSERT_TRUE(h.wait_for("[bystander] ready")) << h.dump();
  const pid_t first = h.pid_of("victim");
  h.supervisor_mut().inject_signal("victim", SIGKILL);
  ASSERT_TRUE(h.wait_for("[launch] victim killed by signal 9, restart 1/3 in 0.05 s")) << h.dump();
  ASSERT_TRUE(h.wait_for("fault: sending signal 9")) << h.dump();
  // The restart prints "ready" a second time, from a new pid.
  const auto t0 = Clock::now();
  while (h.count("[victim] ready") < 2 && Clock::now() - t0 < std::chrono::seconds(3)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ASSERT_EQ(h.count("[victim] ready"), 2u) << h.dump();
  EXPECT_NE(h.pid_of("victim"), first);

  // A stall: stopped, then continued; neither is an exit, so nothing restarts.
  const pid_t second = h.pid_of("victim");
  h.supervisor_mut().inject_signal("victim", SIGSTOP);
  ASSERT_TRUE(h.wait_for("fault: sending signal 19")) << h.dump();
  h.supervisor_mut().inject_signal("victim", SIGCONT);
  ASSERT_TRUE(h.wait_for("fault: sending signal 18")) << h.dump();
  h.supervisor_mut().inject_signal("nobody", SIGKILL);
  ASSERT_TRUE(h.wait_for("fault: signal 9 to nobody not sent: no such process running")) << h.dump();
  EXPECT_EQ(h.pid_of("victim"), second);
  EXPECT_EQ(h.count("[launch] started bystander"), 1u);

  EXPECT_EQ(h.stop(), 0) << h.dump();  // a killed-and-restarted process ends cleanly on the stop
  const auto& r = h.supervisor().results();
  EXPECT_EQ(r[0].starts, 2);
  EXPECT_EQ(r[0].restarts, 1);
  EXPECT_TRUE(r[0].clean);
}

TEST(Supervisor, GivesUpByPolicyAndKeepsTheOthersRunning) {
  SupervisorHarness h({child_spec("doomed", {"--exit", "1"}, on_failure(2, 0.05, 0.06)),
                       child_spec("oneshot", {"--exit", "3"}),  // restart: never
                       child_spec("steady", {})},
                      quiet());
  ASSERT_TRUE(h.wait_for("[launch] doomed exited with status 1, giving up after 2 restarts")) << h.dump();
  ASSERT_TRUE(h.wait_for("[launch] oneshot exited with status 3, not restarted (restart: never)")) << h.dump();
  EXPECT_EQ(h.count("restart 2/2 in 0.06 s"), 1u) << h.dump();  // capped by backoff_max_s
  ASSERT_TRUE(h.wait_for("[steady] ready")) << h.dump();
  EXPECT_EQ(h.count("[launch] steady stopped"), 0u);

  EXPECT_EQ(h.stop(), 1) << h.dump();  // not everything ended cleanly
  const auto& r = h.supervisor().results();
  EXPECT_TRUE(r[0].gave_up);
  EXPECT_FALSE(r[0].clean);
  EXPECT_EQ(r[0].starts, 3);
  EXPECT_EQ(r[0].last_exit, "exited with status 1");
  EXPECT_TRUE(r[1].gave_up);
  EXPECT_EQ(r[1].starts, 1);
  EXPECT_TRUE(r[2].clean);
}

TEST(Supervisor, KillsAChildThatIgnoresSigtermAfterTheGracePeriod) {
  SupervisorHarness h({child_spec("stubborn", {"--ignore-term"}), child_spec("polite", {})}, quiet(0.3));
  ASSERT_TRUE(h.wait_for("[stubborn] ready")) << h.dump();
  ASSERT_TRUE(h.wait_for("[polite] ready")) << h.dump();
  const pid_t stubborn = h.pid_of("stubborn");
  const auto t0 = Clock::now();
  EXPECT_EQ(h.stop(), 1) << h.dump();
  const double took = std::chrono::duration<double>(Clock::now() - t0).count();
  EXPECT_GE(took, 0.3);
  EXPECT_LT(took, 10.0);  // not a speed check: the stop must not wait for a child that ignores SIGTERM
  EXPECT_EQ(h.count("[launch] stubborn did not stop within 0.3 s, sending SIGKILL"), 1u) << h.dump();
  EXPECT_EQ(h.count("[launch] stubborn stopped (killed by signal 9)"), 1u) << h.dump();
  EXPECT_TRUE(is_gone(stubborn));
  const auto& r = h.supervisor().results();
  EXPECT_TRUE(r[0].killed);
  EXPECT_FALSE(r[0].clean);
  EXPECT_TRUE(r[1].clean);
  EXPECT_FALSE(r[1].killed);
}

TEST(Supervisor, FlushesAPartialLineAndEndsWhenNothingIsLeft) {
  SupervisorHarness h({child_spec("brief", {"--lines", "1", "--partial", "--exit", "0"})}, quiet());
  EXPECT_EQ(h.wait_done(), 0) << h.dump();
  EXPECT_EQ(h.count("[brief] no newline"), 1u) << h.dump();
  EXPECT_EQ(h.count("[launch] no process left to run"), 1u);
}

TEST(Supervisor, StopsByItselfAfterTheDuration) {
  SupervisorOptions o = quiet();
  o.duration_s = 0.3;
  const auto t0 = Clock::now();
  SupervisorHarness h({child_spec("timed", {})}, o);
  EXPECT_EQ(h.wait_done(), 0) << h.dump();
  EXPECT_GE(std::chrono::duration<double>(Clock::now() - t0).count(), 0.3);
  EXPECT_EQ(h.count("[launch] stopping: duration of 0.3 s elapsed"), 1u) << h.dump();
}

TEST(Supervisor, AnExecFailureIsReportedAndCountsAsAFailedRun) {
  SupervisorHarness h({{"ghost", {"/nonexistent/mav_ghost"}, {}, on_failure(1, 0.01), ""}}, quiet());
  EXPECT_EQ(h.wait_done(), 1) << h.dump();
  EXPECT_EQ(h.count("[launch] ghost failed to start: cannot execute /nonexistent/mav_ghost: No such file"), 2u)
      << h.dump();
  EXPECT_EQ(h.count("giving up after 1 restarts"), 1u) << h.dump();
}

TEST(Supervisor, PassesArgumentsAndEnvironment) {
  auto spec = child_spec("shown", {"--show-args", "two words"});
  spec.env = {{"MAV_TEST_ENV", "hello"}};
  SupervisorHarness h({spec}, quiet());
  ASSERT_TRUE(h.wait_for("[shown] ready")) << h.dump();
  EXPECT_EQ(h.count("[shown] args: --show-args two words"), 1u) << h.dump();
  EXPECT_EQ(h.count("[shown] env: hello"), 1u) << h.dump();
  EXPECT_EQ(h.stop(), 0);
}

TEST(Supervisor, SigtermToTheLauncherStopsEverything) {
  SupervisorOptions o = quiet();
  o.handle_signals = true;
  SupervisorHarness h({child_spec("a", {}), child_spec("b", {})}, o);
  ASSERT_TRUE(h.wait_for("[a] ready")) << h.dump();
  ASSERT_TRUE(h.wait_for("[b] ready")) << h.dump();
  ::kill(::getpid(), SIGTERM);  // handled by the supervisor while run() executes
  EXPECT_EQ(h.wait_done(), 0) << h.dump();
  EXPECT_EQ(h.count("[launch] stopping: received SIGTERM"), 1u) << h.dump();
  EXPECT_EQ(h.count("got SIGTERM"), 2u) << h.dump();
}

TEST(Supervisor, ChildrenDieWithAKilledLauncher) {
  // Become the subreaper so the orphaned child is reparented to this process and can be awaited.
  ASSERT_EQ(::prctl(PR_SET_CHILD_SUBREAPER, 1), 0);
  int report[2];
  ASSERT_EQ(::pipe(report), 0);
  const pid_t launcher = ::fork();
  ASSERT_GE(launcher, 0);
  if (launcher == 0) {  // the launcher: no gtest here, only _exit
    ::close(report[0]);
    mav::launch::Supervisor s({child_spec("orphan", {})}, quiet(), [&](std::string_view line) {
      const std::string l = std::string(line) + "\n";
      [[maybe_unused]] const ssize_t n = ::write(report[1], l.data(), l.size());
    });
    ::_exit(s.run());
  }
  ::close(report[1]);
  std::string got;
  char buf[256];
  while (got.find("[orphan] ready") == std::string::npos) {
    const ssize_t n = ::read(report[0], buf, sizeof buf);
    if (n <= 0) break;
    got.append(buf, static_cast<std::size_t>(n));
  }
  ::close(report[0]);
  ASSERT_NE(got.find("[orphan] ready"), std::string::npos) << got;
  const auto at = got.find("started orphan (pid ");
  ASSERT_NE(at, std::string::npos) << got;
  const pid_t orphan = static_cast<pid_t>(std::stol(got.substr(at + 20)));

  ::kill(launcher, SIGKILL);
  ASSERT_EQ(::waitpid(launcher, nullptr, 0), launcher);
  // PR_SET_PDEATHSIG delivers SIGTERM to the orphan (whose "got SIGTERM" then meets a pipe with
  // no reader, so it may end by SIGPIPE); either way it ends, and it is now ours to reap.
  int status = 0;
  pid_t r = 0;
  for (int i = 0; i < 200 && r == 0; ++i) {
    r = ::waitpid(orphan, &status, WNOHANG);
    if (r == 0) ::usleep(10'000);
  }
  ::prctl(PR_SET_CHILD_SUBREAPER, 0);
  if (r != orphan) ::kill(orphan, SIGKILL);
  ASSERT_EQ(r, orphan) << "the child outlived its launcher by 2 s";
  EXPECT_TRUE(WIFEXITED(status) || (WIFSIGNALED(status) && WTERMSIG(status) == SIGPIPE)) << status;
}

TEST(Supervisor, AStdoutWithoutReaderDoesNotEndTheLauncherMidStop) {
  // `mav launch ... | tee`: Ctrl-C ends tee too, and the launcher's "stopping" line then meets a
  // pipe with no reader. With SIGPIPE at its default the launcher died there, its children
  // orphaned; handled, it drops the line and stops everything as usual.
  int out[2];
  ASSERT_EQ(::pipe(out), 0);
  const pid_t launcher = ::fork();
  ASSERT_GE(launcher, 0);
  if (launcher == 0) {  // the launcher: no gtest here, only _exit
    ::close(out[0]);
    ::dup2(out[1], STDOUT_FILENO);
    ::close(out[1]);
    SupervisorOptions o = quiet();
    o.handle_signals = true;
    mav::launch::Supervisor s({child_spec("quiet", {})}, o);  // the default sink: lines to fd 1
    ::_exit(s.run());
  }
  ::close(out[1]);
  std::string got;
  char buf[256];
  while (got.find("[quiet] ready") == std::string::npos) {
    const ssize_t n = ::read(out[0], buf, sizeof buf);
    if (n <= 0) break;
    got.append(buf, static_cast<std::size_t>(n));
  }
  ::close(out[0]);  // the reader is gone
  ASSERT_NE(got.find("[quiet] ready"), std::string::npos) << got;
  ASSERT_EQ(::kill(launcher, SIGTERM), 0);
  int status = 0;
  ASSERT_EQ(::waitpid(launcher, &status, 0), launcher);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0)
      << (WIFSIGNALED(status) ? "killed by signal " + std::to_string(WTERMSIG(status)) : "status " + std::to_string(status));
}

}  // namespace
