// The base station's mapper and planner as processes over DDS, driven by this test as the
// direct VO (semi-dense depth maps), the state estimator (a vehicle at the origin, heading +x)
// and the front camera's camera_info:
//  - a trunk 3 m ahead: the mapper's obstacle map holds it in all three hypotheses, the planner
//    steers around it (not the straight trajectory, every point clear of the trunk), and the
//    three OctoMaps go out in binary form;
//  - a depth map of the wrong size, one with a NaN pose and a stale one are dropped and counted;
//  - a wall across the whole view: no safe trajectory, a stop at the vehicle, DEGRADED;
//  - on SIGTERM the mapper writes mean.bt near.bt far.bt (--save).
#include <cmath>
#include <cstring>
#include <filesystem>
#include <map>
#include <mutex>

#include <Eigen/Geometry>
#include <octomap/OcTree.h>

#include "dds_test_domain.hpp"
#include "mav_msgconv/depth_map_conversions.hpp"
#include "mav_mappingPubSubTypes.h"
#include "mav_perceptionPubSubTypes.h"
#include "mav_planningPubSubTypes.h"
#include "mav_runtime/pubsub.hpp"
#include "mav_runtime/topics.hpp"
#include "mav_simPubSubTypes.h"
#include "mav_statePubSubTypes.h"
#include "mav_systemPubSubTypes.h"
#include "process.hpp"
#include "sensor_msgsPubSubTypes.h"

using namespace mav;

namespace {

constexpr int kWidth = 160, kHeight = 120;
constexpr double kF = 100.0, kCx = 79.5, kCy = 59.5;

std::int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

/// A level camera looking along world +x from the vehicle at (0, 0, 1.5) (mount 8 cm ahead, 2 cm up).
msg::DepthMap depth_map(std::int64_t t_ns, std::uint32_t seq, int u_min, int u_max, double depth_m, int width = kWidth,
                        int height = kHeight) {
  msg::DepthMap m;
  m.vehicle_id("mav1");
  m.header().t_ns(t_ns);
  m.header().seq(seq);
  m.header().frame_id("cam_front");
  m.keyframe_id(1);
  m.keyframe_t_ns(t_ns);
  m.width(static_cast<std::uint32_t>(width));
  m.height(static_cast<std::uint32_t>(height));
  m.fx_px(kF);
  m.fy_px(kF);
  m.cx_px(kCx);
  m.cy_px(kCy);
  m.keyframe_pos_w_m({0.08, 0.0, 1.52});
  // R_world_cam columns: camera x (right) = -y, camera y (down) = -z, camera z = +x.
  Eigen::Matrix3d R;
  R << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  const Eigen::Quaterniond q(R);
  m.keyframe_quat_w_c({q.x(), q.y(), q.z(), q.w()});
  m.scale_m_per_unit(1.0f);
  cv::Mat inv(height, width, CV_32FC1, cv::Scalar(0.0f)), var(height, width, CV_32FC1, cv::Scalar(0.0f));
  for (int v = 0; v < height; ++v) {
    for (int u = u_min; u <= u_max && u < width; ++u) {
      inv.at<float>(v, u) = static_cast<float>(1.0 / depth_m);
      var.at<float>(v, u) = 1e-4f;  // sigma 0.01 /m: the three hypotheses agree
    }
  }
  mav::msgconv::set_depth_pixels(m, inv, var);
  return m;
}

struct Observed {
  std::mutex mutex;
  std::map<std::string, std::map<std::string, std::uint64_t>> counters;  // component -> name -> value
  std::map<std::string, msg::ComponentState> state;
  std::map<std::string, std::string> detail;
  std::optional<msg::Trajectory> trajectory;
  std::size_t trajectories = 0;
  std::array<std::uint32_t, 3> obstacle_counts{};
  std::size_t octomaps = 0, octomap_bytes = 0;
};

/// A fresh folder for the test's logs and files.
std::string fresh_dir(const std::string& name) {
  const std::string dir = ::testing::TempDir() + "/" + name + "_" + std::to_string(::getpid());
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

std::string source_dir() { return std::getenv("MAV_SOURCE_DIR") ? std::getenv("MAV_SOURCE_DIR") : "."; }

/// Every component's heartbeat (state, detail, counters) and the obstacle map's counts, into `seen`.
struct Observation {
  runtime::Subscriber<msg::HeartbeatPubSubType> heartbeats;
  runtime::Subscriber<msg::ObstacleMapPubSubType> obstacles;
};
Observation observe(runtime::Participant& participant, Observed& seen) {
  Observation o;
  o.heartbeats = runtime::make_subscriber<msg::HeartbeatPubSubType>(
      participant, runtime::topic_name("mav1", runtime::Stream::kHeartbeat), "status",
      [&seen](const msg::Heartbeat& hb, const runtime::ReceiveInfo&) {
        std::lock_guard<std::mutex> lock(seen.mutex);
        seen.state[hb.component_name()] = hb.state();
        seen.detail[hb.component_name()] = hb.detail();
        for (const auto& c : hb.counters()) seen.counters[hb.component_name()][c.name()] = c.value();
      });
  o.obstacles = runtime::make_subscriber<msg::ObstacleMapPubSubType>(
      participant, runtime::topic_name("mav1", runtime::Stream::kObstacleMap), "bulk",
      [&seen](const msg::ObstacleMap& m, const runtime::ReceiveInfo&) {
        std::lock_guard<std::mutex> lock(seen.mutex);
        seen.obstacle_counts = m.counts();
      });
  return o;
}

/// The front camera as both tests' depth maps assume it: kWidth x kHeight, f = kF, no distortion.
sensor_msgs::msg::CameraInfo front_camera_info() {
  sensor_msgs::msg::CameraInfo info;
  info.header().frame_id("cam_front");
  info.width(kWidth);
  info.height(kHeight);
  info.distortion_model("plumb_bob");
  info.d(std::vector<double>(5, 0.0));
  info.k({kF, 0, kCx, 0, kF, kCy, 0, 0, 1});
  info.r({1, 0, 0, 0, 1, 0, 0, 0, 1});
  info.p({kF, 0, kCx, 0, 0, kF, kCy, 0, 0, 0, 1, 0});
  return info;
}

builtin_interfaces::msg::Time stamp_of(std::int64_t t_ns) {
  builtin_interfaces::msg::Time t;
  t.sec(static_cast<std::int32_t>(t_ns / 1'000'000'000));
  t.nanosec(static_cast<std::uint32_t>(t_ns % 1'000'000'000));
  return t;
}

/// The test's own participant on its own domain, watching heartbeats and obstacle maps.
class PlanningNodes : public ::testing::Test {
 protected:
  const std::string dir = fresh_dir(::testing::UnitTest::GetInstance()->current_test_info()->name());
  const std::string src = source_dir();
  const int domain = test::test_domain_id();
  test::TestParticipant test_participant{"planning_nodes_test"};
  runtime::Participant& participant = test_participant.participant();
  Observed seen;
  const Observation observation = observe(participant, seen);

  /// Waits up to 20 s for `ok` to hold, evaluated under the observation's lock.
  bool wait_for(const std::function<bool()>& ok) {
    return test::wait_until(
        [&] {
          std::lock_guard<std::mutex> lock(seen.mutex);
          return ok();
        },
        std::chrono::seconds(20));
  }
};

}  // namespace

TEST_F(PlanningNodes, MapPlanAroundATrunkRefuseBadInputStopAtAWall) {
  auto trajectory_sub = runtime::make_subscriber<msg::TrajectoryPubSubType>(
      participant, runtime::topic_name("mav1", runtime::Stream::kTrajectory), "command",
      [&](const msg::Trajectory& t, const runtime::ReceiveInfo&) {
        std::lock_guard<std::mutex> lock(seen.mutex);
        seen.trajectory = t;
        ++seen.trajectories;
      });
  auto octomap_sub = runtime::make_subscriber<msg::OccupancyMapPubSubType>(
      participant, runtime::topic_name("mav1", runtime::Stream::kOccupancyMap), "bulk",
      [&](const msg::OccupancyMap& m, const runtime::ReceiveInfo&) {
        std::lock_guard<std::mutex> lock(seen.mutex);
        ++seen.octomaps;
        seen.octomap_bytes = m.data().size();
      });
  auto state_pub = runtime::make_publisher<msg::VehicleStatePubSubType>(
      participant, runtime::topic_name("mav1", runtime::Stream::kState), "state_history");  // as the estimator publishes it
  auto depth_pub = runtime::make_publisher<msg::DepthMapPubSubType>(
      participant, runtime::topic_name("mav1", runtime::Stream::kDepthMap), "bulk");
  auto info_pub = runtime::make_publisher<sensor_msgs::msg::CameraInfoPubSubType>(
      participant, runtime::topic_name("mav1", runtime::Stream::kFrontCameraInfo), "latched");
  const sensor_msgs::msg::CameraInfo info = front_camera_info();
  info_pub.publish(info);

  const std::string common = " --heartbeat-period 0.2 --domain " + std::to_string(domain);
  test::ChildProcess mapper(test::bin_dir() + "/mav_mapper --config " + src + "/config/mapper/mapper.yaml --save " +
                                dir + "/maps" + common,
                            dir + "/mapper.log");
  test::ChildProcess planner(test::bin_dir() + "/mav_planner --config " + src + "/config/planner/planner.yaml" + common,
                             dir + "/planner.log");
  std::jthread estimator([&](std::stop_token stop) {
    std::uint32_t seq = 0;
    while (!stop.stop_requested()) {
      msg::VehicleState s;
      s.vehicle_id("mav1");
      s.header().t_ns(now_ns());
      s.header().seq(seq++);
      s.pos_w_m({0.0, 0.0, 1.5});
      s.valid(true);
      state_pub.publish(s);
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  });
  const auto logs = [&] { return test::slurp(dir + "/mapper.log") + "\n" + test::slurp(dir + "/planner.log"); };
  const auto counter = [&](const std::string& component, const std::string& name) -> std::uint64_t {
    const auto c = seen.counters.find(component);
    if (c == seen.counters.end()) return 0;
    const auto v = c->second.find(name);
    return v == c->second.end() ? 0 : v->second;
  };
  ASSERT_TRUE(wait_for([&] { return seen.state.count("mapper") && seen.state.count("planner"); })) << logs();
  info_pub.publish(info);

  // A trunk 3 m ahead, 0.6 m wide (pixels 70..90 at f = 100 px): steer around it.
  std::uint32_t seq = 0;
  std::jthread vo([&](std::stop_token stop) {
    while (!stop.stop_requested()) {
      depth_pub.publish(depth_map(now_ns() - 20'000'000, seq++, 70, 90, 3.0));
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
  });
  EXPECT_TRUE(wait_for([&] {
    return seen.obstacle_counts[0] > 0 && seen.obstacle_counts[1] > 0 && seen.obstacle_counts[2] > 0 &&
           seen.trajectory && seen.trajectory->library_index() > 0 && seen.octomaps >= 3;
  })) << "obstacles " << seen.obstacle_counts[0] << " trajectories " << seen.trajectories << "\n"
      << logs();
  {
    std::lock_guard<std::mutex> lock(seen.mutex);
    ASSERT_TRUE(seen.trajectory);
    const msg::Trajectory& t = *seen.trajectory;
    ASSERT_GE(t.points().size(), 2u);
    EXPECT_NEAR(t.points()[0].pos_w_m()[0], 0.0, 1e-6);
    // Every point clear of the trunk (x 3.08 m, |y| <= 0.3 m) by the vehicle's radius.
    for (const auto& p : t.points()) {
      const double dx = std::max(0.0, std::abs(p.pos_w_m()[0] - 3.1) - 0.05);
      const double dy = std::max(0.0, std::abs(p.pos_w_m()[1]) - 0.3);
      EXPECT_GT(std::hypot(dx, dy), 0.35) << "point at " << p.pos_w_m()[0] << ", " << p.pos_w_m()[1];
    }
    EXPECT_GT(seen.octomap_bytes, 0u);
  }
  vo.request_stop();
  vo.join();

  // Bad input: the wrong size for the camera, a NaN keyframe pose, a stale stamp.
  depth_pub.publish(depth_map(now_ns(), seq++, 70, 90, 3.0, 80, 60));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  msg::DepthMap nan_pose = depth_map(now_ns(), seq++, 70, 90, 3.0);
  nan_pose.keyframe_pos_w_m()[1] = NAN;
  depth_pub.publish(nan_pose);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  depth_pub.publish(depth_map(now_ns() - 5'000'000'000, seq++, 70, 90, 3.0));
  EXPECT_TRUE(wait_for([&] {
    return counter("mapper", "depth.wrong_size") >= 1 && counter("mapper", "rt/mav1/vo/depth.rejected") >= 1 &&
           counter("mapper", "depth.stale") >= 1;
  })) << "wrong_size " << counter("mapper", "depth.wrong_size") << " rejected "
      << counter("mapper", "rt/mav1/vo/depth.rejected") << " stale " << counter("mapper", "depth.stale") << "\n"
      << logs();

  // A wall across the whole view 1.5 m ahead: nothing is safe; stop at the vehicle.
  std::jthread wall([&](std::stop_token stop) {
    while (!stop.stop_requested()) {
      depth_pub.publish(depth_map(now_ns() - 20'000'000, seq++, 0, kWidth - 1, 1.5));
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
  });
  EXPECT_TRUE(wait_for([&] {
    return seen.trajectory && seen.trajectory->library_index() == -1 && seen.state["planner"] == msg::COMPONENT_DEGRADED &&
           seen.detail["planner"].find("no safe trajectory") != std::string::npos;
  })) << "planner '" << seen.detail["planner"] << "'\n"
      << logs();
  {
    std::lock_guard<std::mutex> lock(seen.mutex);
    ASSERT_TRUE(seen.trajectory);
    for (const auto& p : seen.trajectory->points()) {
      EXPECT_NEAR(p.pos_w_m()[0], 0.0, 1e-6);
      EXPECT_EQ(p.vel_w_mps()[0], 0.0);
    }
    EXPECT_GE(counter("planner", "plans.no_safe_trajectory"), 1u);
  }
  wall.request_stop();
  wall.join();
  estimator.request_stop();
  estimator.join();
  EXPECT_EQ(planner.stop(), 0) << logs();
  EXPECT_EQ(mapper.stop(), 0) << logs();
  for (const char* name : {"mean", "near", "far"}) {
    const std::string path = dir + "/maps/" + name + ".bt";
    ASSERT_TRUE(std::filesystem::exists(path)) << path << "\n" << logs();
    octomap::OcTree tree(0.1);
    EXPECT_TRUE(tree.readBinary(path)) << path;
    EXPECT_GT(tree.getNumLeafNodes(), 0u) << path;
  }
}

// Fig. 9's oracle: the mapper (--mode oracle) maps the simulator's true depth as the sensors
// publish it (REP 118 16UC1 millimetres, 0 = no measurement) at the true attitude. A trunk 3 m
// ahead must appear in all three maps; a 32FC1-only check once refused every such image and the
// oracle flew blind into the pilot's hands.
TEST_F(PlanningNodes, OracleMapsTheSimulatorsMillimetreTrueDepth) {
  auto state_pub = runtime::make_publisher<msg::VehicleStatePubSubType>(
      participant, runtime::topic_name("mav1", runtime::Stream::kState), "state_history");
  auto truth_pub = runtime::make_publisher<msg::GroundTruthPubSubType>(
      participant, runtime::topic_name("mav1", runtime::Stream::kGroundTruth), "truth");
  auto depth_pub = runtime::make_publisher<sensor_msgs::msg::ImagePubSubType>(
      participant, runtime::topic_name("mav1", runtime::Stream::kTrueDepth), "bulk");
  auto info_pub = runtime::make_publisher<sensor_msgs::msg::CameraInfoPubSubType>(
      participant, runtime::topic_name("mav1", runtime::Stream::kFrontCameraInfo), "latched");
  const sensor_msgs::msg::CameraInfo info = front_camera_info();
  info_pub.publish(info);

  test::ChildProcess mapper(test::bin_dir() + "/mav_mapper --mode oracle --config " + src +
                                "/config/mapper/mapper.yaml --heartbeat-period 0.2 --domain " + std::to_string(domain),
                            dir + "/mapper.log");
  std::jthread vehicle([&](std::stop_token stop) {  // the estimator's state and the simulator's truth: level, heading +x
    std::uint32_t seq = 0;
    while (!stop.stop_requested()) {
      const std::int64_t t = now_ns();
      msg::VehicleState s;
      s.vehicle_id("mav1");
      s.header().t_ns(t);
      s.header().seq(seq);
      s.pos_w_m({0.0, 0.0, 1.5});
      s.valid(true);
      state_pub.publish(s);
      msg::GroundTruth g;
      g.vehicle_id("mav1");
      g.header().t_ns(t);
      g.header().seq(seq++);
      g.pos_w_m({0.0, 0.0, 1.5});
      g.quat_w_b({0.0, 0.0, 0.0, 1.0});
      truth_pub.publish(g);
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  });
  ASSERT_TRUE(wait_for([&] { return seen.state.count("mapper") > 0; })) << test::slurp(dir + "/mapper.log");
  info_pub.publish(info);
  std::jthread camera([&](std::stop_token stop) {  // a trunk 3 m ahead (pixels 70..90), sky elsewhere
    while (!stop.stop_requested()) {
      const std::int64_t t_ns = now_ns() - 20'000'000;
      std::vector<std::uint16_t> mm(static_cast<std::size_t>(kWidth) * kHeight, 0);
      for (int v = 0; v < kHeight; ++v)
        for (int u = 70; u <= 90; ++u) mm[static_cast<std::size_t>(v) * kWidth + u] = 3000;
      sensor_msgs::msg::Image m;
      m.header().stamp(stamp_of(t_ns));
      m.header().frame_id("cam_front");
      m.encoding("16UC1");
      m.width(kWidth);
      m.height(kHeight);
      m.step(2 * kWidth);
      m.data().resize(mm.size() * 2);
      std::memcpy(m.data().data(), mm.data(), m.data().size());
      depth_pub.publish(m);
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
  });
  EXPECT_TRUE(wait_for([&] {
    return seen.obstacle_counts[0] > 0 && seen.obstacle_counts[1] > 0 && seen.obstacle_counts[2] > 0 &&
           seen.counters["mapper"]["depth.integrated"] >= 3;
  })) << "obstacles " << seen.obstacle_counts[0] << "\n"
      << test::slurp(dir + "/mapper.log");
  camera.request_stop();
  camera.join();
  vehicle.request_stop();
  vehicle.join();
  EXPECT_EQ(mapper.stop(), 0) << test::slurp(dir + "/mapper.log");
}
