// The controller node over DDS, driven by this test as the state estimator and the planner:
// a good trajectory is tracked (commands flow, heartbeat RUNNING), a trajectory with NaN or a
// jump is refused and counted while the last good one is kept, a silent planner makes it brake
// and hold (DEGRADED, "failsafe"), a silent state estimator makes it command a level hover.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <mutex>

#include "dds_test_domain.hpp"
#include "mav_controlPubSubTypes.h"
#include "mav_planningPubSubTypes.h"
#include "mav_runtime/pubsub.hpp"
#include "mav_runtime/topics.hpp"
#include "mav_statePubSubTypes.h"
#include "mav_systemPubSubTypes.h"
#include "process.hpp"

using namespace mav;

namespace {

std::int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

msg::Trajectory straight_line(std::int64_t stamp_ns, std::uint32_t seq) {
  msg::Trajectory t;
  t.vehicle_id("mav1");
  t.header().t_ns(stamp_ns);
  t.header().seq(seq);
  t.start_t_ns(stamp_ns);
  for (int i = 0; i <= 40; ++i) {
    msg::TrajectoryPoint p;
    p.t_from_start_s(0.5 * i / 1.5);
    p.pos_w_m({0.5 * i, 0.0, 1.5});
    p.vel_w_mps({1.5, 0.0, 0.0});
    t.points().push_back(p);
  }
  return t;
}

}  // namespace

TEST(ControllerNode, TracksRefusesBadTrajectoriesAndFailsSafe) {
  const std::string dir = ::testing::TempDir() + "/controller_node_" + std::to_string(::getpid());
  std::filesystem::create_directories(dir);
  const std::string src = std::getenv("MAV_SOURCE_DIR") ? std::getenv("MAV_SOURCE_DIR") : ".";
  const int domain = test::test_domain_id();
  test::TestParticipant test_participant("controller_node_test");
  runtime::Participant& participant = test_participant.participant();
  std::mutex mutex;
  std::size_t commands = 0;
  double last_pitch = 0.0;
  std::string detail;
  msg::ComponentState state = msg::COMPONENT_STARTING;
  std::uint64_t refused = 0;
  auto command_sub = runtime::make_subscriber<msg::AttitudeCommandPubSubType>(
      participant, runtime::topic_name("mav1", runtime::Stream::kAttitudeCommand), "command",
      [&](const msg::AttitudeCommand& c, const runtime::ReceiveInfo&) {
        std::lock_guard<std::mutex> lock(mutex);
        ++commands;
        last_pitch = c.pitch_rad();
      });
  auto heartbeat_sub = runtime::make_subscriber<msg::HeartbeatPubSubType>(
      participant, runtime::topic_name("mav1", runtime::Stream::kHeartbeat), "status",
      [&](const msg::Heartbeat& hb, const runtime::ReceiveInfo&) {
        if (hb.component_name() != "controller") return;
        std::lock_guard<std::mutex> lock(mutex);
        state = hb.state();
        detail = hb.detail();
        for (const auto& c : hb.counters()) {
          if (c.name() == "trajectory.rejected_by_check") refused = c.value();
        }
      });
  auto state_pub = runtime::make_publisher<msg::VehicleStatePubSubType>(
      participant, runtime::topic_name("mav1", runtime::Stream::kState), "state_history");  // as the estimator publishes it
  auto trajectory_pub = runtime::make_publisher<msg::TrajectoryPubSubType>(
      participant, runtime::topic_name("mav1", runtime::Stream::kTrajectory), "command");

  test::ChildProcess controller(test::bin_dir() + "/mav_controller --config " + src +
                                    "/config/controller/controller.yaml --heartbeat-period 0.2 --domain " +
                                    std::to_string(domain),
                                dir + "/controller.log");
  // The test's "state estimator": a vehicle hovering at the origin, 50 Hz, until told to stop.
  std::atomic<bool> publish_state{true};
  std::jthread estimator([&](std::stop_token stop) {
    std::uint32_t seq = 0;
    while (!stop.stop_requested()) {
      if (publish_state) {
        msg::VehicleState s;
        s.vehicle_id("mav1");
        s.header().t_ns(now_ns());
        s.header().seq(seq++);
        s.pos_w_m({0.0, 0.0, 1.5});
        s.valid(true);
        state_pub.publish(s);
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  });
  auto wait_for = [&](const std::function<bool()>& ok) {
    return test::wait_until(
        [&] {
          std::lock_guard<std::mutex> lock(mutex);
          return ok();
        },
        std::chrono::seconds(15));
  };
  // Tracking: the planner re-sends the line every 200 ms; the vehicle is told to pitch forward.
  std::atomic<bool> publish_trajectory{true};
  std::jthread planner([&](std::stop_token stop) {
    std::uint32_t seq = 0;
    while (!stop.stop_requested()) {
      if (publish_trajectory) trajectory_pub.publish(straight_line(now_ns(), seq++));
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
    }
  });
  EXPECT_TRUE(wait_for([&] { return state == msg::COMPONENT_RUNNING && commands > 20 && last_pitch > 0.01; }))
      << "state " << state << " detail '" << detail << "' commands " << commands << "\n"
      << test::slurp(dir + "/controller.log");

  // Bad trajectories: NaN, and one 50 m away (a jump). Both refused and counted; tracking goes on.
  publish_trajectory = false;
  std::this_thread::sleep_for(std::chrono::milliseconds(250));
  msg::Trajectory nan_trajectory = straight_line(now_ns(), 1000);
  nan_trajectory.points()[3].pos_w_m()[1] = NAN;
  trajectory_pub.publish(nan_trajectory);
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  msg::Trajectory far_away = straight_line(now_ns(), 1001);
  for (auto& p : far_away.points()) p.pos_w_m()[1] += 50.0;
  trajectory_pub.publish(far_away);
  EXPECT_TRUE(wait_for([&] { return refused >= 2; })) << "refused " << refused << "\n" << test::slurp(dir + "/controller.log");

  // Silent planner: brake, then hold; the heartbeat says so.
  EXPECT_TRUE(wait_for([&] {
    return state == msg::COMPONENT_DEGRADED && detail.find("failsafe") != std::string::npos;
  })) << detail;
  // A new trajectory resumes tracking.
  publish_trajectory = true;
  EXPECT_TRUE(wait_for([&] { return state == msg::COMPONENT_RUNNING; })) << detail;
  // Silent state estimator: level hover.
  publish_state = false;
  EXPECT_TRUE(wait_for([&] {
    return state == msg::COMPONENT_DEGRADED && detail.find("no fresh vehicle state") != std::string::npos;
  })) << detail;
  {
    std::lock_guard<std::mutex> lock(mutex);
    EXPECT_EQ(last_pitch, 0.0);  // the level-hover command
  }
  planner.request_stop();
  estimator.request_stop();
  planner.join();
  estimator.join();
  EXPECT_EQ(controller.stop(), 0) << test::slurp(dir + "/controller.log");
  const std::string log_text = test::slurp(dir + "/controller.log");
  EXPECT_NE(log_text.find("refused (non_finite)"), std::string::npos) << log_text;
}
