// The state checkpoint: exact round trip, refusals that name the file, nothing when absent.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <unistd.h>

#include "mav_state_estimator/state_checkpoint.hpp"

namespace mav::state_estimator {
namespace {

std::string temp_path(const char* name) {
  return (std::filesystem::temp_directory_path() / (std::string(name) + "_" + std::to_string(::getpid()))).string();
}

TEST(StateCheckpoint, RoundTripsEveryBit) {
  const std::string path = temp_path("ckpt_round_trip");
  StateCheckpoint c;
  c.t_ns = 123'456'789'012;
  c.pos_w_m = {41.98451234567891, -0.948026, 1.66812};
  c.vel_w_mps = {1.4999999, 0.1 / 3.0, -1e-9};
  c.q_world_body = Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d(0.1, 0.2, 1.0).normalized()));
  write_checkpoint(path, c);
  std::string tmp_prefix(".");  // renamed into place: no ".ckpt_round_trip_<pid>.tmp-..." beside it
  tmp_prefix.append(std::filesystem::path(path).filename().string()).append(".tmp");
  for (const auto& e : std::filesystem::directory_iterator(std::filesystem::path(path).parent_path())) {
    EXPECT_NE(e.path().filename().string().rfind(tmp_prefix, 0), 0u) << e.path();
  }
  const auto back = read_checkpoint(path);
  ASSERT_TRUE(back.has_value());
  EXPECT_EQ(back->t_ns, c.t_ns);
  EXPECT_EQ(back->pos_w_m, c.pos_w_m);  // %.17g: doubles come back exactly
  EXPECT_EQ(back->vel_w_mps, c.vel_w_mps);
  EXPECT_NEAR(back->q_world_body.angularDistance(c.q_world_body), 0.0, 1e-15);
  std::filesystem::remove(path);
}

TEST(StateCheckpoint, NoFileIsNoCheckpoint) { EXPECT_FALSE(read_checkpoint(temp_path("ckpt_absent")).has_value()); }

TEST(StateCheckpoint, RefusesWhatIsNotOneNamingTheFile) {
  const std::string path = temp_path("ckpt_bad");
  const auto refusal = [&](const std::string& text) {
    std::ofstream(path) << text;
    try {
      read_checkpoint(path);
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  EXPECT_NE(refusal("hello 1 2 3").find("not a state checkpoint"), std::string::npos);
  EXPECT_NE(refusal("mav_state_checkpoint 2 0 0 0 0 0 0 0 0 0 0 1").find("version 2"), std::string::npos);
  EXPECT_NE(refusal("mav_state_checkpoint 1 5 1 2 3").find("expected t_ns and 10 numbers"), std::string::npos);
  EXPECT_NE(refusal("mav_state_checkpoint 1 5 nan 0 0 0 0 0 0 0 0 1").find("expected t_ns and 10 numbers"), std::string::npos);
  EXPECT_NE(refusal("mav_state_checkpoint 1 5 0 0 0 0 0 0 0 0 0 2").find("unit length"), std::string::npos);
  EXPECT_NE(refusal("hello").find(path), std::string::npos);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace mav::state_estimator
