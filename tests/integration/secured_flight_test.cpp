// End to end with DDS Security on (issue 9): `mav security init` makes the identities, `mav fly
// --security DIR` starts every host with them and watches with the listen-only observer identity.
// The whole chain must work encrypted — camera_info, video, depth maps, obstacle maps,
// trajectories: a secured flight once "reached its distance" drifting in the wind while every
// component waited for a camera_info that Fast DDS could not decode (signed payloads), so the
// checks are on what each stage produced, not on distance alone. Realtime, low density, 15 m.
#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "process.hpp"

namespace {

std::uint64_t counter(const nlohmann::json& j, const std::string& component, const std::string& name) {
  const auto& c = j["components"][component]["counters"];
  return c.contains(name) ? c[name].get<std::uint64_t>() : 0;
}

}  // namespace

TEST(SecuredFlight, EveryStageWorksEncryptedAndTheObserverWatches) {
  const std::string src = std::getenv("MAV_SOURCE_DIR") ? std::getenv("MAV_SOURCE_DIR") : ".";
  const std::string dir = ::testing::TempDir() + "/secured_flight_" + std::to_string(::getpid());
  std::filesystem::remove_all(dir);
  const auto init = mav::test::run_command(mav::test::bin_dir() + "/mav security init --out " + dir + "/sec");
  ASSERT_EQ(init.exit_code, 0) << init.err;
  const std::string out = dir + "/flight";
  const auto r = mav::test::run_command(mav::test::bin_dir() + "/mav fly --mission " + src +
                                        "/config/missions/demo.yaml --distance 15 --seed 1 --security " + dir +
                                        "/sec --out " + out + " --json");
  const std::string log = mav::test::slurp(out + "/flight.log");
  ASSERT_EQ(r.exit_code, 0) << r.err << "\n" << log;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["end"], "distance reached") << r.out;
  EXPECT_EQ(j["interventions"].get<int>(), 0) << r.out;
  EXPECT_EQ(j["contacts"].get<int>(), 0) << r.out;
  EXPECT_TRUE(j["security"].is_string()) << r.out;
  EXPECT_GT(j["goal_progress_m"].get<double>(), 12.0) << r.out;
  EXPECT_LT(j["autonomous_without_plan_m"].get<double>(), 3.0) << r.out;  // not drifting in a failsafe hover
  // Each stage did its work: the estimator published states (it waits for the down camera's
  // camera_info), the VO depth maps (front camera_info + video), the mapper integrated them,
  // the planner planned on its maps and the controller flew its trajectories.
  EXPECT_GT(counter(j, "state_estimator", "rt/mav1/state.sent"), 100u) << r.out;
  EXPECT_GT(counter(j, "direct_vo", "rt/mav1/vo/depth.sent"), 20u) << r.out;
  EXPECT_GT(counter(j, "mapper", "depth.integrated"), 20u) << r.out;
  EXPECT_GT(counter(j, "planner", "rt/mav1/map/obstacles.received"), 20u) << r.out;
  EXPECT_GT(counter(j, "controller", "rt/mav1/plan/trajectory.received"), 20u) << r.out;
  // Nothing failed to decode (Fast DDS logs it per sample).
  EXPECT_EQ(log.find("Error decoding"), std::string::npos) << log.substr(0, 4000);
}
