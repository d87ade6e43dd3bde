// The direct VO node over DDS on a recorded flight: the sensors component plays a sequence the
// simulator exported (front camera + gyro), this test plays the vehicle's state estimator
// (publishes the recorded body positions as the vehicle state, the VO's metric displacement),
// and the node must track with the metric scale, publish depth maps whose valid pixels carry
// inverse depth and variance, and refuse a malformed frame (counted) without losing track.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>

#include "dds_test_domain.hpp"
#include "mav_msgconv/depth_map_conversions.hpp"
#include "mav_perceptionPubSubTypes.h"
#include "mav_runtime/pubsub.hpp"
#include "mav_runtime/topics.hpp"
#include "mav_sensors/euroc_dataset.hpp"
#include "mav_statePubSubTypes.h"
#include "mav_systemPubSubTypes.h"
#include "process.hpp"
#include "sensor_msgsPubSubTypes.h"

using namespace mav;

TEST(DirectVoNode, TracksARecordedFlightWithMetricScaleAndPublishesDepth) {
  const std::string dir = ::testing::TempDir() + "/direct_vo_node_" + std::to_string(::getpid());
  std::filesystem::create_directories(dir);
  const auto exported = test::run_command(test::bin_dir() + "/mav dataset export --world config/world/forest_high.yaml" +
                                          " --path straight:speed=1.5,duration=6 --overwrite --out " + dir + "/seq");
  ASSERT_EQ(exported.exit_code, 0) << exported.err;
  const sensors::EurocDataset recorded = sensors::EurocDataset::open(dir + "/seq");
  std::ofstream(dir + "/sensors.yaml") << "dataset: " << dir << "/seq\nplayer: {rate: 1.0, loop: false}\n"
                                       << "stamp: recorded\nwait_for_subscribers: 1\nwait_timeout_s: 30\n";
  std::ofstream(dir + "/vo.yaml") << "input: raw\ndepth_rate_hz: 5\nvo:\n  T_body_cam: {xyz_m: [0.08, 0.0, 0.02]}\n";
  const int domain = test::test_domain_id();
  test::TestParticipant test_participant("direct_vo_node_test");
  runtime::Participant& participant = test_participant.participant();

  std::mutex mutex;
  std::vector<msg::VoPose> poses;
  std::size_t depth_maps = 0, depth_valid_pixels = 0, depth_bad_variance = 0;
  std::uint64_t vo_rejected = 0;
  std::string vo_counters;  // the VO's last heartbeat, for failure messages
  auto state_pub = runtime::make_publisher<msg::VehicleStatePubSubType>(
      participant, runtime::topic_name("mav1", runtime::Stream::kState), "state_history");  // as the estimator publishes it
  // The "state estimator": on every IMU sample, the recorded body position at its stamp.
  std::size_t truth_index = 0;
  auto imu_sub = runtime::make_subscriber<sensor_msgs::msg::ImuPubSubType>(
      participant, runtime::topic_name("mav1", runtime::Stream::kImu), "sensor",
      [&](const sensor_msgs::msg::Imu& m, const runtime::ReceiveInfo&) {
        const std::int64_t t = m.header().stamp().sec() * 1'000'000'000LL + m.header().stamp().nanosec();
        const auto& gt = recorded.ground_truth();
        while (truth_index + 1 < gt.size() && gt[truth_index + 1].t_ns <= t) ++truth_index;
        msg::VehicleState s;
        s.vehicle_id("mav1");
        s.header().t_ns(gt[truth_index].t_ns);
        const Eigen::Vector3d& p = gt[truth_index].p_world_body_m;
        s.pos_w_m({p.x(), p.y(), p.z()});
        s.valid(true);
        state_pub.publish(s);
      });
  auto pose_sub = runtime::make_subscriber<msg::VoPosePubSubType>(
      participant, runtime::topic_name("mav1", runtime::Stream::kVoPose), "state",
      [&](const msg::VoPose& m, const runtime::ReceiveInfo&) {
        std::lock_guard<std::mutex> lock(mutex);
        poses.push_back(m);
      });
  auto depth_sub = runtime::make_subscriber<msg::DepthMapPubSubType>(
      participant, runtime::topic_name("mav1", runtime::Stream::kDepthMap), "bulk",
      [&](const msg::DepthMap& m, const runtime::ReceiveInfo&) {
        std::lock_guard<std::mutex> lock(mutex);
        ++depth_maps;
        // Semi-dense: only pixels with an estimate travel, each with a positive inverse depth
        // and variance (check_depth_pixels is what the mapper and viewer accept).
        const auto bad = mav::msgconv::check_depth_pixels(m);
        EXPECT_FALSE(bad) << *bad;
        depth_valid_pixels += m.pixel_index().size();
        for (float var : m.inv_depth_var()) depth_bad_variance += !(var > 0.0f);
      });
  auto heartbeat_sub = runtime::make_subscriber<msg::HeartbeatPubSubType>(
      participant, runtime::topic_name("mav1", runtime::Stream::kHeartbeat), "status",
      [&](const msg::Heartbeat& hb, const runtime::ReceiveInfo&) {
        if (hb.component_name() != "direct_vo") return;
        std::lock_guard<std::mutex> lock(mutex);
        vo_counters.clear();
        for (const auto& c : hb.counters()) {
          if (c.name() == "frames.rejected_by_vo") vo_rejected = c.value();
          if (c.value() != 0) vo_counters += c.name() + " " + std::to_string(c.value()) + "; ";
        }
      });
  auto bad_frame_pub = runtime::make_publisher<sensor_msgs::msg::ImagePubSubType>(
      participant, runtime::topic_name("mav1", runtime::Stream::kFrontImage), "sensor");

  test::ChildProcess vo(test::bin_dir() + "/mav_direct_vo --config " + dir + "/vo.yaml --heartbeat-period 0.2 --domain " +
                            std::to_string(domain),
                        dir + "/vo.log");
  test::ChildProcess sensors(test::bin_dir() + "/mav_sensors --config " + dir + "/sensors.yaml --domain " +
                                 std::to_string(domain),
                             dir + "/sensors.log");
  // Half-way through, frames of the wrong size arrive on the camera topic.
  std::this_thread::sleep_for(std::chrono::seconds(3));
  sensor_msgs::msg::Image bad;
  bad.header().stamp().sec(3);
  bad.header().stamp().nanosec(10'000'000);
  bad.width(320);
  bad.height(240);
  bad.step(320);
  bad.encoding("mono8");
  bad.data(std::vector<std::uint8_t>(320 * 240, 128));
  // The node runs on the newest frame, so a bad one can be replaced by the next good frame before
  // the VO sees it (counted as dropped_busy): send a few, 150 ms apart.
  for (int i = 0; i < 5; ++i) {
    bad_frame_pub.publish(bad);
    std::this_thread::sleep_for(std::chrono::milliseconds(150));
  }
  // The playback ends after 6 s; the sensors process exits on its own.
  EXPECT_TRUE(test::wait_until([&] { return sensors.finished(); }, std::chrono::seconds(40)));
  // On a loaded machine every bad frame above can lose that race; with no good frame left to
  // replace them, these reach the VO for certain (a newer stamp than the last good frame).
  bad.header().stamp().sec(60);
  for (int i = 0; i < 3; ++i) {
    bad.header().stamp().nanosec(static_cast<std::uint32_t>(i) * 100'000'000u);
    bad_frame_pub.publish(bad);
    std::this_thread::sleep_for(std::chrono::milliseconds(150));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(800));
  EXPECT_EQ(vo.stop(), 0) << test::slurp(dir + "/vo.log");
  const std::string vo_log = test::slurp(dir + "/vo.log");

  std::lock_guard<std::mutex> lock(mutex);
  ASSERT_GT(poses.size(), 40u) << vo_log;  // most of the 90 frames (the VO runs on the newest)
  std::size_t good = 0;
  double worst_m = 0.0;
  for (const auto& p : poses) {
    if (p.status() != msg::TRACKING_GOOD) continue;
    ++good;
    // The truth camera centre at the pose's stamp (the recorded body pose x the mount).
    const auto& gt = recorded.ground_truth();
    auto it = std::lower_bound(gt.begin(), gt.end(), p.header().t_ns(),
                               [](const sensors::GroundTruthSample& s, std::int64_t t) { return s.t_ns < t; });
    ASSERT_NE(it, gt.end());
    const Eigen::Vector3d cam = it->p_world_body_m + it->q_world_body * Eigen::Vector3d(0.08, 0.0, 0.02);
    worst_m = std::max(worst_m, (Eigen::Vector3d(p.pos_w_m()[0], p.pos_w_m()[1], p.pos_w_m()[2]) - cam).norm());
    EXPECT_TRUE(p.imu_prior_used());
  }
  std::map<int, int> statuses;
  for (const auto& p : poses) ++statuses[static_cast<int>(p.status())];
  std::string histogram;
  for (const auto& [s, n] : statuses) histogram += " status " + std::to_string(s) + ": " + std::to_string(n);
  // The VO's internal unit depends on its bootstrap (the first baselines); what must hold is that
  // the metric scale it estimates has settled: the last 2 s agree within 5 %.
  double scale_min = 1e9, scale_max = 0.0;
  for (const auto& p : poses) {
    if (p.status() != msg::TRACKING_GOOD || p.header().t_ns() < poses.back().header().t_ns() - 2'000'000'000LL) continue;
    scale_min = std::min(scale_min, static_cast<double>(p.scale_m_per_unit()));
    scale_max = std::max(scale_max, static_cast<double>(p.scale_m_per_unit()));
  }
  EXPECT_LT(scale_max / scale_min, 1.05);
  EXPECT_GT(good, 30u) << histogram << " (last usable fraction " << poses.back().usable_pixel_fraction() << ")\n"
                       << vo_log;
  std::string trace;
  for (std::size_t i = 0; i < poses.size(); i += 3) {
    const auto& p = poses[i];
    trace += "t " + std::to_string(1e-9 * static_cast<double>(p.header().t_ns())) + " status " +
             std::to_string(static_cast<int>(p.status())) + " kf " + std::to_string(p.keyframe_id()) + " x " +
             std::to_string(p.pos_w_m()[0]) + " scale " + std::to_string(p.scale_m_per_unit()) + " usable " +
             std::to_string(p.usable_pixel_fraction()) + "\n";
  }
  // 9 m flown; the bound allows the first second, while the metric scale converges (the live
  // bootstrap can start with an internal unit far from 1 m: see the direct VO issue note).
  EXPECT_LT(worst_m, 0.5) << trace << vo_log;
  EXPECT_GT(depth_maps, 5u);
  EXPECT_GT(depth_valid_pixels, 10000u);
  EXPECT_EQ(depth_bad_variance, 0u);
  EXPECT_GE(vo_rejected, 1u) << vo_counters << "\n" << vo_log;
  EXPECT_NE(vo_log.find("refused by the VO"), std::string::npos) << vo_log;
}
