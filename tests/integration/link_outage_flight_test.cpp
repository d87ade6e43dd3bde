// End to end: the radio link between the vehicle and the base station goes down for 2 s in the
// middle of a flight (`mav fly --link outage_at_s=14,outage_s=2`, every host on lossy-udp, every
// datagram across the link lost). No trajectory reaches the controller; it brakes to a hover on
// its trajectory timeout, and flies on when trajectories come again (the planner planned on its
// last map all along). Realtime, low density, 30 m, seed 1: no contact, the vehicle stopped
// during the outage, and the mission was finished.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "process.hpp"

namespace {

struct PathSample {
  double t_s, x_m, y_m;
};

std::vector<PathSample> read_path(const std::string& file) {
  std::ifstream in(file);
  std::vector<PathSample> out;
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::istringstream s(line);
    PathSample p{};
    char comma = 0;
    s >> p.t_s >> comma >> p.x_m >> comma >> p.y_m;
    out.push_back(p);
  }
  return out;
}

}  // namespace

TEST(LinkOutageFlight, BrakesToAHoverWhileTheLinkIsDownAndFliesOnAfter) {
  const std::string src = std::getenv("MAV_SOURCE_DIR") ? std::getenv("MAV_SOURCE_DIR") : ".";
  const std::string out = ::testing::TempDir() + "/link_outage_" + std::to_string(::getpid());
  std::filesystem::remove_all(out);
  const auto r = mav::test::run_command(mav::test::bin_dir() + "/mav fly --mission " + src +
                                        "/config/missions/demo.yaml --distance 30 --seed 1 "
                                        "--link outage_at_s=14,outage_s=2 --out " + out + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err << "\n" << mav::test::slurp(out + "/flight.log");
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["end"], "distance reached") << r.out;
  EXPECT_EQ(j["contacts"].get<int>(), 0) << r.out;
  EXPECT_EQ(j["interventions"].get<int>(), 0) << r.out;
  // The controller entered its failsafe (besides the one before the first trajectory, at start).
  EXPECT_GE(j["components"]["controller"]["counters"]["failsafe.entries"].get<int>(), 1) << r.out;

  // Speed every 0.1 s of simulated time. The outage starts 14 s after each process's first
  // datagram, within about a second of the simulator's t = 0: the vehicle, at 1.5 m/s before it,
  // nearly stops in [13, 19] s, and is at cruise again after.
  const auto path = read_path(out + "/path.csv");
  ASSERT_GT(path.size(), 200u);
  double slowest_in_outage = 1e9, fastest_before = 0.0, fastest_after = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i) {
    const double v = std::hypot(path[i].x_m - path[i - 1].x_m, path[i].y_m - path[i - 1].y_m) / 0.1;
    const double t = path[i].t_s;
    if (t >= 13.0 && t <= 19.0) slowest_in_outage = std::min(slowest_in_outage, v);
    if (t >= 8.0 && t < 13.0) fastest_before = std::max(fastest_before, v);
    if (t > 19.0) fastest_after = std::max(fastest_after, v);
  }
  EXPECT_GT(fastest_before, 1.2);
  EXPECT_LT(slowest_in_outage, 0.3) << "the vehicle did not brake while the link was down";
  EXPECT_GT(fastest_after, 1.2) << "the vehicle did not fly on after the link came back";
}
