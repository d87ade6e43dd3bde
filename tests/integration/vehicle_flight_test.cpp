// A short end-to-end flight of the vehicle side over DDS, as `mav launch` runs it: the simulator,
// the sensor models, the optical-flow state estimator and the controller, each its own process on
// this test's domain, and `mav fly course` standing in for the planner. The vehicle must fly the
// fixed course on its own estimate, and when the trajectory stops coming (a link loss) it must
// brake and hold its position (seed Sec. V; the guide's safe behaviour).
#include <cmath>
#include <filesystem>
#include <fstream>
#include <mutex>

#include <Eigen/Core>

#include "dds_test_domain.hpp"
#include "mav_runtime/pubsub.hpp"
#include "mav_runtime/topics.hpp"
#include "mav_simPubSubTypes.h"
#include "mav_statePubSubTypes.h"
#include "mav_systemPubSubTypes.h"
#include "process.hpp"

using namespace mav;

namespace {

/// Horizontal distance from p to the zig-zag course `mav fly course --segments 4` publishes:
/// 5 m segments from the origin, headings alternately +15 and -15 degrees (30 degree turns).
double distance_to_course(double x, double y, int segments) {
  double best = 1e9, px = 0.0, py = 0.0;
  for (int i = 0; i < segments; ++i) {
    const double heading = (i % 2 == 0 ? 1.0 : -1.0) * 0.2618;
    const double qx = px + 5.0 * std::cos(heading), qy = py + 5.0 * std::sin(heading);
    const double dx = qx - px, dy = qy - py;
    const double t = std::clamp(((x - px) * dx + (y - py) * dy) / (dx * dx + dy * dy), 0.0, 1.0);
    best = std::min(best, std::hypot(x - (px + t * dx), y - (py + t * dy)));
    px = qx;
    py = qy;
  }
  return best;
}

struct TruthSample {
  std::int64_t t_ns;
  double x, y, z, vx, vy;
};

}  // namespace

TEST(VehicleFlight, FliesTheCourseOnItsOwnEstimateThenBrakesAndHoldsWhenTheTrajectoryStops) {
  const std::string dir = ::testing::TempDir() + "/vehicle_flight_" + std::to_string(::getpid());
  std::filesystem::create_directories(dir);
  const std::string src = std::getenv("MAV_SOURCE_DIR") ? std::getenv("MAV_SOURCE_DIR") : ".";
  // Trees well away from the course: this flight is about estimation and control.
  std::ofstream(dir + "/world.yaml") << "seed: 4\npreset: low\nx_min_m: 60\nx_max_m: 120\ny_min_m: -30\ny_max_m: 30\n";
  std::ofstream(dir + "/sim.yaml") << "world: " << dir << "/world.yaml\nmode: realtime\nreal_time_factor: 1.0\n"
                                   << "simulation:\n  wind: {seed: 5, mean_world_mps: [0.0, 1.0, 0.0]}\n";
  // The front camera is not used here: keep it small and cheap.
  std::ofstream(dir + "/sensors.yaml")
      << "backend: sim\nworld: " << dir << "/world.yaml\njpeg_quality: 0\n"
      << "sim:\n  front_camera:\n    rate_hz: 5\n    intrinsics: {width_px: 64, height_px: 48, fx_px: 40, fy_px: 40, "
         "cx_px: 31.5, cy_px: 23.5}\n  true_depth: false\n";
  const int domain = test::test_domain_id();
  std::ofstream(dir + "/deploy.yaml")
      << "domain: " << domain << "\ntransport: shm\nvehicle: mav1\nhosts:\n"
      << "  sim:\n    components:\n      - {name: sim, component: sim, config: " << dir << "/sim.yaml}\n"
      << "  vehicle:\n    components:\n"
      << "      - {name: sensors, component: sensors, config: " << dir << "/sensors.yaml}\n"
      << "      - {name: state_estimator, component: state_estimator, config: " << src
      << "/config/state_estimator/sim.yaml, args: [--use-sim-time]}\n"
      << "      - {name: controller, component: controller, config: " << src
      << "/config/controller/controller.yaml, args: [--use-sim-time]}\n";

  test::TestParticipant test_participant("vehicle_flight_test");
  runtime::Participant& participant = test_participant.participant();
  std::mutex mutex;
  std::vector<TruthSample> truth;
  std::vector<std::pair<std::int64_t, Eigen::Vector3d>> estimated_velocity, estimated_position;
  std::size_t collisions = 0;
  std::string controller_failsafe_detail;  // what the controller's heartbeat said while in failsafe
  auto truth_sub = runtime::make_subscriber<msg::GroundTruthPubSubType>(
      participant, runtime::topic_name("mav1", runtime::Stream::kGroundTruth), "truth",
      [&](const msg::GroundTruth& gt, const runtime::ReceiveInfo&) {
        std::lock_guard<std::mutex> lock(mutex);
        const auto& v = gt.vel_w_mps();
        truth.push_back({gt.header().t_ns(), gt.pos_w_m()[0], gt.pos_w_m()[1], gt.pos_w_m()[2], v[0], v[1]});
      });
  auto state_sub = runtime::make_subscriber<msg::VehicleStatePubSubType>(
      participant, runtime::topic_name("mav1", runtime::Stream::kState), "state",
      [&](const msg::VehicleState& s, const runtime::ReceiveInfo&) {
        if (s.source() != msg::STATE_CAMERA_UPDATE) return;
        std::lock_guard<std::mutex> lock(mutex);
        estimated_velocity.emplace_back(s.header().t_ns(), Eigen::Vector3d(s.vel_w_mps()[0], s.vel_w_mps()[1], 0.0));
        estimated_position.emplace_back(s.header().t_ns(), Eigen::Vector3d(s.pos_w_m()[0], s.pos_w_m()[1], 0.0));
      });
  auto collision_sub = runtime::make_subscriber<msg::CollisionEventPubSubType>(
      participant, runtime::topic_name("mav1", runtime::Stream::kCollision), "event",
      [&](const msg::CollisionEvent&, const runtime::ReceiveInfo&) {
        std::lock_guard<std::mutex> lock(mutex);
        ++collisions;
      });
  auto heartbeats = runtime::make_subscriber<msg::HeartbeatPubSubType>(
      participant, runtime::topic_name("mav1", runtime::Stream::kHeartbeat), "status",
      [&](const msg::Heartbeat& hb, const runtime::ReceiveInfo&) {
        if (hb.component_name() != "controller") return;
        std::lock_guard<std::mutex> lock(mutex);
        if (hb.state() == msg::COMPONENT_DEGRADED && hb.detail().find("failsafe") != std::string::npos) {
          controller_failsafe_detail = hb.detail();
        }
      });

  test::ChildProcess system(test::bin_dir() + "/mav launch " + dir + "/deploy.yaml --duration 40", dir + "/launch.log");
  // Let everything start and the estimator settle on the hover, then fly 4 x 5 m at 1.5 m/s.
  std::this_thread::sleep_for(std::chrono::seconds(4));
  const auto fly = test::run_command(test::bin_dir() + "/mav fly course --use-sim-time --segments 4 --duration-s 16 " +
                                     "--domain " + std::to_string(domain));
  ASSERT_EQ(fly.exit_code, 0) << fly.err;
  std::size_t flown_until = 0;
  {
    std::lock_guard<std::mutex> lock(mutex);
    flown_until = truth.size();
  }
  // The trajectory has stopped: the controller's failsafe brakes, then holds.
  std::this_thread::sleep_for(std::chrono::seconds(5));
  EXPECT_EQ(system.stop(), 0);
  const std::string launch_log = test::slurp(dir + "/launch.log");

  std::lock_guard<std::mutex> lock(mutex);
  ASSERT_GT(truth.size(), 1000u) << launch_log;
  // Flown: reached the end region of the course (x ~ 19.3 m), close to it all along, in the air.
  double max_x = 0.0, max_off_course = 0.0, min_z = 1e9;
  std::size_t worst = 0;
  for (std::size_t i = 0; i < flown_until; ++i) {
    max_x = std::max(max_x, truth[i].x);
    const double off = distance_to_course(truth[i].x, truth[i].y, 4);
    if (off > max_off_course) {
      max_off_course = off;
      worst = i;
    }
    min_z = std::min(min_z, truth[i].z);
  }
  EXPECT_GT(max_x, 18.0) << launch_log;
  EXPECT_LT(max_off_course, 1.0) << "at t = " << 1e-9 * static_cast<double>(truth[worst].t_ns) << " s, ("
                                  << truth[worst].x << ", " << truth[worst].y << ")\n"
                                  << launch_log;
  EXPECT_GT(min_z, 0.7) << launch_log;
  EXPECT_EQ(collisions, 0u);
  // The estimate it flew on: camera-rate velocity against the truth at the same stamps.
  std::size_t k = 0;
  double sum_sq = 0.0;
  std::size_t n = 0;
  for (const auto& [t, v] : estimated_velocity) {
    while (k + 1 < truth.size() && truth[k + 1].t_ns <= t) ++k;
    if (truth[k].t_ns != t) continue;  // a truth sample lost on the best-effort stream
    const Eigen::Vector3d v_true(truth[k].vx, truth[k].vy, 0.0);
    sum_sq += (v - v_true).squaredNorm();
    ++n;
  }
  ASSERT_GT(n, 200u);
  // And its position at the end of the flight, against the truth (both from the take-off point).
  const auto& [t_end, p_end] = estimated_position.back();
  std::size_t j = 0;
  while (j + 1 < truth.size() && truth[j + 1].t_ns <= t_end) ++j;
  EXPECT_LT(std::hypot(p_end.x() - truth[j].x, p_end.y() - truth[j].y), 0.5)
      << "estimate (" << p_end.x() << ", " << p_end.y() << ") truth (" << truth[j].x << ", " << truth[j].y << ")";
  EXPECT_LT(std::sqrt(sum_sq / static_cast<double>(n)), 0.3);
  // Held: in the last two seconds the vehicle stays put and the controller says why.
  const TruthSample& last = truth.back();
  for (std::size_t i = truth.size() - 400; i < truth.size(); ++i) {
    EXPECT_LT(std::hypot(truth[i].x - last.x, truth[i].y - last.y), 0.5) << "drifting while holding";
  }
  EXPECT_FALSE(controller_failsafe_detail.empty()) << "the controller never reported its failsafe\n" << launch_log;
}
