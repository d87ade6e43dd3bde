// Lockstep: the simulator advances only when the sensors component and a pilot (this test,
// closing the loop on the ground truth through the runtime's LockstepMember) have finished each
// tick and nothing either sent is in flight, so two flights with the same seeds are identical
// to the last bit, whatever the machine's speed; the sensors publish exactly one IMU sample per
// truth step and the frames at their rates, and the pilot, a member, takes every one of them.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <mutex>

#include "dds_test_domain.hpp"
#include "mav_controlPubSubTypes.h"
#include "mav_runtime/lockstep.hpp"
#include "mav_runtime/pubsub.hpp"
#include "mav_runtime/topics.hpp"
#include "mav_simPubSubTypes.h"
#include "process.hpp"
#include "sensor_msgsPubSubTypes.h"

using namespace mav;

namespace {

struct TruthRecord {
  std::int64_t t_ns;
  std::array<double, 3> p, v;
  std::array<double, 4> q;
  bool operator==(const TruthRecord&) const = default;
};

struct FlightLog {
  std::vector<TruthRecord> truth;
  std::size_t imu = 0;
  std::size_t front_frames = 0;
  std::size_t down_frames = 0;
};

std::string write(const std::string& path, const std::string& text) {
  std::ofstream(path) << text;
  return path;
}

/// Flies 2 s of lockstep simulation with this process as the pilot and returns what it saw.
FlightLog fly(const std::string& dir, int domain) {
  write(dir + "/world.yaml",
        "seed: 5\npreset: high\nx_min_m: -20\nx_max_m: 60\ny_min_m: -20\ny_max_m: 20\nclear_radius_m: 3\n");
  write(dir + "/sim.yaml", "world: " + dir + "/world.yaml\nmode: lockstep\nlockstep_components: [sensors, pilot]\n"
                           "duration_s: 2.0\nsimulation:\n  wind: {seed: 3, mean_world_mps: [0.5, 0.5, 0], "
                           "gusts: {enabled: true, rate_per_s: 1.0}}\n");
  write(dir + "/sensors.yaml",
        "backend: sim\nworld: " + dir + "/world.yaml\njpeg_quality: 0\nsim:\n"
        "  front_camera: {rate_hz: 15, intrinsics: {width_px: 160, height_px: 120, fx_px: 100, fy_px: 100, "
        "cx_px: 79.5, cy_px: 59.5}}\n"
        "  down_camera: {rate_hz: 50, intrinsics: {width_px: 80, height_px: 60, fx_px: 50, fy_px: 50, cx_px: 39.5, "
        "cy_px: 29.5}}\n  true_depth: false\n");
  write(dir + "/deploy.yaml", "domain: " + std::to_string(domain) + "\ntransport: shm\nvehicle: mav1\nhosts:\n"
                              "  sim:\n    components:\n      - {name: sim, component: sim, config: " + dir + "/sim.yaml, args: [--lockstep]}\n"
                              "  vehicle:\n    components:\n      - {name: sensors, component: sensors, config: " + dir +
                              "/sensors.yaml, args: [--lockstep]}\n");

  runtime::Logger log(runtime::LogLevel::kWarn);
  runtime::Counters counters;
  runtime::ParticipantOptions po;
  po.domain_id = domain;
  po.name = "pilot";
  po.lockstep = runtime::LockstepRole::kMember;
  po.lockstep_exempt_topics = runtime::lockstep_exempt_topics("mav1");
  runtime::Participant participant(po, log, counters);
  std::atomic<std::int64_t> tick_ns{0};
  participant.set_source_clock([&] { return tick_ns.load() + 1; });
  runtime::LockstepMember member(participant, "mav1", "pilot", [&](std::int64_t t) { tick_ns = t; }, {});
  const auto topic = [](runtime::Stream s) { return runtime::topic_name("mav1", s); };

  std::mutex mutex;
  FlightLog flight;
  auto commands = runtime::make_publisher<msg::AttitudeCommandPubSubType>(participant, topic(runtime::Stream::kAttitudeCommand), "command");
  auto truth = runtime::make_subscriber<msg::GroundTruthPubSubType>(
      participant, topic(runtime::Stream::kGroundTruth), "truth",
      [&](const msg::GroundTruth& gt, const runtime::ReceiveInfo&) {
        std::lock_guard<std::mutex> lock(mutex);
        const std::int64_t t = gt.header().t_ns();
        if (flight.truth.empty() || t > flight.truth.back().t_ns) {
          flight.truth.push_back({t, gt.pos_w_m(), gt.vel_w_mps(), gt.quat_w_b()});
          // A pilot: fly forward at 1 m/s, hold the lateral position and the height.
          msg::AttitudeCommand c;
          c.vehicle_id("mav1");
          c.header().t_ns(t);
          c.pitch_rad(std::clamp(0.3 * (1.0 - gt.vel_w_mps()[0]), -0.3, 0.3));
          c.roll_rad(std::clamp(0.3 * gt.pos_w_m()[1] + 0.3 * gt.vel_w_mps()[1], -0.3, 0.3));
          c.yaw_mode(msg::YAW_RATE);
          c.vertical_mode(msg::VERTICAL_CLIMB_RATE);
          c.climb_rate_mps(std::clamp(1.0 * (1.6 - gt.pos_w_m()[2]), -1.0, 1.0));
          commands.publish(c);
        }
      });
  auto imu = runtime::make_subscriber<sensor_msgs::msg::ImuPubSubType>(
      participant, topic(runtime::Stream::kImu), "sensor_record", [&](const sensor_msgs::msg::Imu&, const runtime::ReceiveInfo&) {
        std::lock_guard<std::mutex> lock(mutex);
        ++flight.imu;
      });
  auto front = runtime::make_subscriber<sensor_msgs::msg::ImagePubSubType>(
      participant, topic(runtime::Stream::kFrontImage), "sensor_record",
      [&](const sensor_msgs::msg::Image&, const runtime::ReceiveInfo&) {
        std::lock_guard<std::mutex> lock(mutex);
        ++flight.front_frames;
      });
  auto down = runtime::make_subscriber<sensor_msgs::msg::ImagePubSubType>(
      participant, topic(runtime::Stream::kDownImage), "sensor_record",
      [&](const sensor_msgs::msg::Image&, const runtime::ReceiveInfo&) {
        std::lock_guard<std::mutex> lock(mutex);
        ++flight.down_frames;
      });

  member.start();
  test::ChildProcess launch(test::bin_dir() + "/mav launch " + dir + "/deploy.yaml", dir + "/launch.log");
  const bool done = test::wait_until(
      [&] {
        std::lock_guard<std::mutex> lock(mutex);
        return !flight.truth.empty() && flight.truth.back().t_ns >= 2'000'000'000LL;
      },
      std::chrono::seconds(60));
  EXPECT_TRUE(done) << test::slurp(dir + "/launch.log");
  // Let the last step's sensor samples arrive before stopping.
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_EQ(launch.stop(), 0) << test::slurp(dir + "/launch.log");
  member.stop();
  std::lock_guard<std::mutex> lock(mutex);
  return flight;
}

}  // namespace

TEST(SimLockstep, SameSeedsGiveTheSameFlight) {
  const std::string base = ::testing::TempDir() + "/lockstep_" + std::to_string(::getpid());
  std::filesystem::create_directories(base + "/a");
  std::filesystem::create_directories(base + "/b");
  const int domain = test::test_domain_id();
  const FlightLog first = fly(base + "/a", domain);
  const FlightLog second = fly(base + "/b", domain);

  ASSERT_EQ(first.truth.size(), 401u);  // t = 0 .. 2 s at 200 Hz
  EXPECT_EQ(first.truth.front().t_ns, 0);
  EXPECT_EQ(first.truth.back().t_ns, 2'000'000'000LL);
  ASSERT_EQ(second.truth.size(), first.truth.size());
  for (std::size_t i = 0; i < first.truth.size(); ++i) {
    ASSERT_EQ(first.truth[i], second.truth[i]) << "flights diverge at step " << i;
  }
  // The pilot flew it forward.
  EXPECT_GT(first.truth.back().p[0], 0.5);
  // One IMU sample per truth step and frames at their rates, every one taken: the pilot is a
  // lockstep member, so the simulator waited for it to take each. The samples the sensors wrote
  // at the last tick (t = 2 s) belong to a tick that never ran.
  EXPECT_EQ(first.imu, 400u);
  EXPECT_EQ(first.front_frames, 30u);
  EXPECT_EQ(first.down_frames, 100u);
  EXPECT_EQ(second.imu, first.imu);
}
