// The vertical slice, as a user runs it: `mav launch` starts the sensors component (EuRoC
// playback of a synthetic sequence) and the monitor from a deploy file; a subscriber in this
// test receives every frame and IMU sample at the recorded rate, sees both heartbeats, and the
// launcher stops everything cleanly. On shared memory and on UDP loopback.
#include <fstream>
#include <mutex>
#include <set>
#include <thread>

#include "dds_test_domain.hpp"
#include "mav_runtime/pubsub.hpp"
#include "mav_runtime/rate_meter.hpp"
#include "mav_runtime/topics.hpp"
#include "mav_sensors/euroc_synthetic.hpp"
#include "mav_systemPubSubTypes.h"
#include "process.hpp"
#include "sensor_msgsPubSubTypes.h"

using namespace mav;

class VerticalSlice : public ::testing::TestWithParam<runtime::Transport> {};

TEST_P(VerticalSlice, LaunchPlaysEurocToSubscribers) {
  const std::string transport(runtime::to_string(GetParam()));
  const std::string dir = ::testing::TempDir() + "/slice_" + transport;
  sensors::SyntheticOptions synth;
  synth.frame_count = 40;  // 2 s at 20 Hz
  synth.seed = 7;
  sensors::write_synthetic_euroc(synth, dir + "/euroc");
  std::ofstream(dir + "/sensors.yaml") << "dataset: " << dir << "/euroc\n"
                                       << "player: {rate: 1.0, loop: false}\n"
                                       << "stamp: recorded\nwait_for_subscribers: 2\nwait_timeout_s: 20\n";
  std::ofstream(dir + "/monitor.yaml") << "expect_components: [sensors]\nreport_period_s: 0.5\n";
  const int domain = test::test_domain_id();
  std::ofstream(dir + "/deploy.yaml") << "domain: " << domain << "\ntransport: " << transport << "\nvehicle: mav1\n"
                                      << "hosts:\n  vehicle:\n    components:\n"
                                      << "      - {name: sensors, component: sensors, config: " << dir << "/sensors.yaml}\n"
                                      << "  base_station:\n    components:\n"
                                      << "      - {name: monitor, component: monitor, config: " << dir << "/monitor.yaml}\n";

  test::TestParticipant test_participant("slice_test", GetParam());
  runtime::Participant& participant = test_participant.participant();
  std::mutex mutex;
  std::vector<std::int64_t> frame_stamps;
  std::size_t imu_count = 0;
  std::set<std::string> components;
  runtime::RateMeter rate(100);
  auto to_ns = [](const builtin_interfaces::msg::Time& t) { return t.sec() * 1'000'000'000LL + t.nanosec(); };
  auto images = runtime::make_subscriber<sensor_msgs::msg::ImagePubSubType>(
      participant, runtime::topic_name("mav1", runtime::Stream::kFrontImage), "sensor",
      [&](const sensor_msgs::msg::Image& m, const runtime::ReceiveInfo& info) {
        std::lock_guard<std::mutex> lock(mutex);
        frame_stamps.push_back(to_ns(m.header().stamp()));
        rate.add_arrival_ns(info.receive_t_ns);
        EXPECT_EQ(m.width(), 376u);
        EXPECT_EQ(m.data().size(), 376u * 240u);
      });
  auto imu = runtime::make_subscriber<sensor_msgs::msg::ImuPubSubType>(
      participant, runtime::topic_name("mav1", runtime::Stream::kImu), "sensor",
      [&](const sensor_msgs::msg::Imu&, const runtime::ReceiveInfo&) {
        std::lock_guard<std::mutex> lock(mutex);
        ++imu_count;
      });
  auto heartbeats = runtime::make_subscriber<msg::HeartbeatPubSubType>(
      participant, runtime::topic_name("mav1", runtime::Stream::kHeartbeat), "status",
      [&](const msg::Heartbeat& hb, const runtime::ReceiveInfo&) {
        std::lock_guard<std::mutex> lock(mutex);
        components.insert(hb.component_name());
      });

  const auto result = test::run_command(test::bin_dir() + "/mav launch " + dir + "/deploy.yaml --duration 5");
  EXPECT_EQ(result.exit_code, 0) << result.out << result.err;
  EXPECT_NE(result.out.find("[sensors] "), std::string::npos);
  EXPECT_NE(result.out.find("[monitor] "), std::string::npos);
  EXPECT_NE(result.out.find("playback done: 40 frames"), std::string::npos) << result.out;
  EXPECT_NE(result.out.find("all processes ended cleanly"), std::string::npos) << result.out;

  std::lock_guard<std::mutex> lock(mutex);
  // The camera stream is best effort (as a real camera's is): on a loaded machine a frame may be
  // dropped on the way, so allow two; every stamp that arrives is on the recorded 20 Hz grid.
  ASSERT_GE(frame_stamps.size(), 38u);
  ASSERT_LE(frame_stamps.size(), 40u);
  for (std::size_t i = 1; i < frame_stamps.size(); ++i) {
    const std::int64_t gap = frame_stamps[i] - frame_stamps[i - 1];
    EXPECT_GT(gap, 0) << "frame " << i;
    EXPECT_EQ(gap % synth.camera_period_ns(), 0) << "frame " << i;
  }
  EXPECT_NEAR(rate.stats().rate_hz, 20.0, 2.0);
  EXPECT_GE(imu_count, 380u);  // 200 Hz over the 1.95 s between the first and last frame
  EXPECT_EQ(components.count("sensors"), 1u);
  EXPECT_EQ(components.count("monitor"), 1u);
  EXPECT_EQ(images.rejected(), 0u);
}

INSTANTIATE_TEST_SUITE_P(Transports, VerticalSlice, ::testing::Values(runtime::Transport::kShm, runtime::Transport::kUdp),
                         [](const auto& info) { return std::string(runtime::to_string(info.param)); });
