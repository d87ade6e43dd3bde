// End to end (issue 9, "Bad input"): a realtime demo flight while `mav fly --garbage 50` sends
// 50 bad samples a second onto every one of the system's 25 topics — raw garbage and
// type-correct absurd samples (NaN, huge values, wrong sizes, stamps decades away) in turn. Every
// node keeps running, refuses them and counts them, and the flight goes on: the mission is
// finished without a contact, with at most the one intervention a flight without garbage may need.
#include <filesystem>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "process.hpp"

TEST(GarbageFlight, EveryNodeRefusesBadSamplesOnEveryTopicAndTheFlightGoesOn) {
  const std::string src = std::getenv("MAV_SOURCE_DIR") ? std::getenv("MAV_SOURCE_DIR") : ".";
  const std::string out = ::testing::TempDir() + "/garbage_flight_" + std::to_string(::getpid());
  std::filesystem::remove_all(out);
  const auto r = mav::test::run_command(mav::test::bin_dir() + "/mav fly --mission " + src +
                                        "/config/missions/demo.yaml --distance 30 --seed 1 --garbage 50@3 --out " +
                                        out + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err << "\n" << mav::test::slurp(out + "/flight.log");
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["end"], "distance reached") << r.out;
  EXPECT_EQ(j["contacts"].get<int>(), 0) << r.out;
  EXPECT_LE(j["interventions"].get<int>(), 1) << r.out;
  EXPECT_TRUE(j["all_components_clean"].get<bool>()) << "a component crashed or was restarted\n" << r.out;

  ASSERT_TRUE(j.contains("garbage")) << r.out;
  EXPECT_EQ(j["garbage"]["topics"].get<int>(), 25);
  EXPECT_GT(j["garbage"]["garbage"].get<long>(), 1000);
  EXPECT_GT(j["garbage"]["absurd"].get<long>(), 1000);
  // The harness's own watch refused what was sent to it (heartbeats of no process, events beyond
  // the simulated clock): its figures are the flight's, not the garbage's.
  EXPECT_GT(j["harness_rejected_samples"].get<long>(), 0);
  for (const auto& [name, c] : j["components"].items()) {
    EXPECT_TRUE(name == "sim" || name == "sensors" || name == "state_estimator" || name == "controller" ||
                name == "direct_vo" || name == "mapper" || name == "planner" || name == "monitor")
        << "a heartbeat of '" << name << "' reached the summary";
  }
  // Each node refused and counted bad samples on the inputs it reads.
  const auto counter = [&](const std::string& component, const std::string& name) -> long {
    const auto& counters = j["components"][component]["counters"];
    return counters.contains(name) ? counters[name].get<long>() : 0;
  };
  EXPECT_GT(counter("sim", "rt/mav1/control/attitude.rejected"), 0);
  EXPECT_GT(counter("sensors", "rt/mav1/sim/ground_truth.rejected"), 0);
  EXPECT_GT(counter("state_estimator", "rt/mav1/imu.rejected"), 0);
  EXPECT_GT(counter("state_estimator", "rt/mav1/camera/down/image_raw.rejected"), 0);
  EXPECT_GT(counter("controller", "rt/mav1/state.rejected"), 0);
  EXPECT_GT(counter("controller", "rt/mav1/plan/trajectory.rejected") + counter("controller", "trajectory.rejected_by_check"), 0);
  EXPECT_GT(counter("direct_vo", "rt/mav1/camera/front/image_raw/compressed.rejected"), 0);
  EXPECT_GT(counter("mapper", "rt/mav1/vo/depth.rejected"), 0);
  EXPECT_GT(counter("planner", "rt/mav1/map/obstacles.rejected"), 0);
  // And each kept doing its work at its rate, not merely running: a garbage clock decades ahead,
  // once taken, stopped the controller's steps and made every state stale to the planner while
  // the flight still "reached its distance" (the controller ran 60 steps in 45 s, the planner
  // made 25 plans). The controller steps at 20 Hz; the planner and the mapper work per depth
  // map (~9 Hz in a clean flight).
  const double sim_s = j["sim_time_s"].get<double>();
  EXPECT_GT(counter("controller", "control_steps"), static_cast<long>(0.8 * 20.0 * sim_s)) << r.out;
  EXPECT_GT(counter("planner", "plans"), static_cast<long>(3.0 * sim_s)) << r.out;
  EXPECT_GT(counter("mapper", "depth.integrated"), static_cast<long>(3.0 * sim_s)) << r.out;
  EXPECT_EQ(counter("mapper", "depth.wrong_size"), 0) << "a corrupt camera_info changed the mapper's camera\n" << r.out;
  EXPECT_GT(counter("controller", "rt/clock.rejected"), 0);
  // Heartbeats of made-up names with the right vehicle: the monitor lists a bounded number.
  EXPECT_GT(counter("monitor", "rt/mav1/status.rejected") + counter("monitor", "heartbeats.refused_table_full"), 0);
  std::filesystem::remove_all(out);
}
