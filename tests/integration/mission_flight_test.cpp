// End to end: `mav fly --mission --lockstep` flies the whole system — sim, sensors, state
// estimator, controller, direct VO, mapper, planner, monitor, each its own process over DDS —
// for 30 m through the low-density forest in gusty wind, and the vehicle makes progress toward
// the goal with at most one intervention of the simulator's safety pilot. The harness's own
// outputs (summary, report page, pictures, per-stage pipeline records, the flight's deploy
// file) are checked too. Flown twice: in lockstep the same seed gives the same flight, pose for
// pose, however loaded the machine is — the first with the live viewer watching, the second
// without.
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "process.hpp"

namespace {

std::vector<std::string> lines_of(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

mav::test::RunResult fly(const std::string& out, const std::string& extra = "") {
  const std::string src = std::getenv("MAV_SOURCE_DIR") ? std::getenv("MAV_SOURCE_DIR") : ".";
  std::filesystem::remove_all(out);
  return mav::test::run_command(mav::test::bin_dir() + "/mav fly --mission " + src +
                                "/config/missions/demo.yaml --lockstep --distance 30 --seed 1 --out " + out + " --json" +
                                extra);
}

/// The viewer is built where websocketpp and cpp-httplib are installed (deploy/setup.sh does).
bool have_viewer() { return std::filesystem::exists(mav::test::bin_dir() + "/mav_viewer"); }

}  // namespace

TEST(MissionFlight, ThirtyMetresThroughTheLowDensityForestInLockstepTwice) {
  const std::string out = ::testing::TempDir() + "/mission_flight_" + std::to_string(::getpid());
  // The first flight with the live viewer (`--view`, as the README's demo): it prints the page's
  // URL, and, watching only, changes nothing of the flight (the second, without it, is the same).
  const auto r = fly(out, have_viewer() ? " --view" : "");
  ASSERT_EQ(r.exit_code, 0) << r.err << "\n" << mav::test::slurp(out + "/flight.log");
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["end"], "distance reached") << r.out;
  EXPECT_GE(j["autonomous_distance_m"].get<double>(), 30.0);
  EXPECT_LE(j["interventions"].get<int>(), 1) << r.out;
  // Toward the goal, not just anywhere: at least half the distance flown brought it nearer.
  EXPECT_GE(j["goal_progress_m"].get<double>(), 15.0) << r.out;
  // Flown by the flight software, not drifted in a failsafe hover (take-off waits for a plan).
  EXPECT_LT(j["autonomous_without_plan_m"].get<double>(), 5.0) << r.out;
  EXPECT_TRUE(j["all_components_clean"].get<bool>()) << r.out;
  for (const char* c : {"sim", "sensors", "state_estimator", "controller", "direct_vo", "mapper", "planner"})
    EXPECT_TRUE(j["components"].contains(c)) << c << " sent no heartbeat\n" << r.out;
  for (const char* f : {"summary.json", "topdown.png", "deploy.yaml", "sim.yaml", "world.yaml", "flight.log",
                        "report.html", "latency.png", "resources.png", "qos.xml", "controller.yaml", "mapper.yaml",
                        "estimate_drift.png"})
    EXPECT_TRUE(std::filesystem::exists(out + "/" + f)) << f;
  // Every camera frame's way through the chain is followed: each stage, down to the controller's
  // command on the plan of that frame, was reached by frames (the figures themselves are for
  // docs/results.md: no timing here).
  ASSERT_TRUE(j.contains("pipeline")) << r.out;
  ASSERT_EQ(j["pipeline"]["stages"].size(), 6u);
  for (const auto& s : j["pipeline"]["stages"]) EXPECT_GT(s["frames"].get<int>(), 0) << s.dump();
  EXPECT_GT(j["pipeline"]["realtime_factor"].get<double>(), 0.0);
  // The Fig. 6-style example (image | estimated depth | true depth) of the report.
  ASSERT_FALSE(j["frames"].empty()) << r.out;
  EXPECT_TRUE(std::filesystem::exists(out + "/" + j["frames"][0]["file"].get<std::string>()));
  // The state estimate the planner flies in stays near the truth over the flight.
  EXPECT_GT(j["estimate_drift"]["samples"].get<int>(), 10);
  EXPECT_LT(j["estimate_drift"]["max_position_error_m"].get<double>(), 3.0) << j["estimate_drift"].dump();
  EXPECT_EQ(j["timing"], "lockstep");
  if (have_viewer()) {
    EXPECT_NE(r.err.find("live view: open http://127.0.0.1:"), std::string::npos) << r.err;
    EXPECT_TRUE(j["components"].contains("viewer")) << "the viewer sent no heartbeat\n" << r.out;
  }

  // The same seed again: the same flight. The harness stops each when it sees the distance
  // reached, a moment apart; up to there every 0.1 s pose is the same to the last printed digit.
  const std::string again = out + "_again";
  const auto r2 = fly(again);
  ASSERT_EQ(r2.exit_code, 0) << r2.err << "\n" << mav::test::slurp(again + "/flight.log");
  const nlohmann::json j2 = nlohmann::json::parse(r2.out);
  EXPECT_EQ(j2["interventions"], j["interventions"]);
  const auto a = lines_of(out + "/path.csv"), b = lines_of(again + "/path.csv");
  const std::size_t n = std::min(a.size(), b.size());
  ASSERT_GT(n, 150u) << "path.csv: " << a.size() << " and " << b.size() << " lines";  // 15 s of flight
  for (std::size_t i = 0; i < n; ++i) ASSERT_EQ(a[i], b[i]) << "the flights diverge at line " << i + 1;
}
