// `mav fly course`: stands in for the planner on a live system - publishes the controller's fixed
// course (12 segments of 5 m, the one `mav mission course` flies offline) as the vehicle's
// trajectory, re-stamped every period as a receding-horizon planner would, so the vehicle-side
// components (state estimator, controller) can be flown end to end over DDS. Stopping it is a
// link loss: the controller brakes and holds position.
#include <CLI/CLI.hpp>

#include <atomic>
#include <iostream>

#include "controller_commands.hpp"
#include "mav_controller_eval/sim_loop.hpp"
#include "mav_planningPubSubTypes.h"
#include "mav_runtime/pubsub.hpp"
#include "mav_runtime/topics.hpp"
#include "rosgraph_msgsPubSubTypes.h"
#include "stop_signal.hpp"
#include "tool_participant.hpp"

namespace mav::tools {

namespace {

struct FlyCourseFlags {
  DdsFlags dds;
  std::string vehicle = "mav1";
  bool use_sim_time = false;
  double period_s = 0.1;  // the planner's rate: the controller brakes after 0.35 s without a trajectory
  double duration_s = 0.0;
  int segments = 12;
  double speed_mps = 1.5;
  double height_m = 1.5;
};

std::int64_t wall_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

msg::Trajectory to_msg(const controller::Trajectory& t, const std::string& vehicle, std::int64_t stamp_ns,
                       std::uint32_t seq) {
  msg::Trajectory m;
  m.vehicle_id(vehicle);
  m.header().t_ns(stamp_ns);
  m.header().seq(seq);
  m.header().frame_id("world");
  m.start_t_ns(t.start_t_ns);
  m.library_index(-2);  // not from the trajectory library: the fixed course
  for (const auto& p : t.points) {
    msg::TrajectoryPoint q;
    q.t_from_start_s(p.t_from_start_s);
    q.pos_w_m({p.pos_w_m.x(), p.pos_w_m.y(), p.pos_w_m.z()});
    q.vel_w_mps({p.vel_w_mps.x(), p.vel_w_mps.y(), p.vel_w_mps.z()});
    q.yaw_rad(p.yaw_rad);
    m.points().push_back(q);
  }
  return m;
}

int run_fly_course(const FlyCourseFlags& flags) {
  ToolParticipant tool(flags.dds, "fly course");
  std::atomic<std::int64_t> sim_ns{-1};
  runtime::Subscriber<rosgraph_msgs::msg::ClockPubSubType> clock;
  if (flags.use_sim_time) {
    clock = runtime::make_subscriber<rosgraph_msgs::msg::ClockPubSubType>(
        *tool.participant, runtime::topic_name(flags.vehicle, runtime::Stream::kClock), "state",
        [&](const rosgraph_msgs::msg::Clock& c, const runtime::ReceiveInfo&) {
          sim_ns = static_cast<std::int64_t>(c.clock().sec()) * 1'000'000'000LL + c.clock().nanosec();
        });
  }
  auto pub = runtime::make_publisher<msg::TrajectoryPubSubType>(
      *tool.participant, runtime::topic_name(flags.vehicle, runtime::Stream::kTrajectory), "command");
  controller::Trajectory course =
      controller::eval::make_course(flags.segments, 5.0, 0.5236, flags.speed_mps, flags.height_m);
  std::uint32_t seq = 0;
  bool started = false;
  StopSignal stop;
  stop.run(std::chrono::duration<double>(flags.period_s), std::chrono::duration<double>(flags.duration_s), [&] {
    const std::int64_t now = flags.use_sim_time ? sim_ns.load() : wall_ns();
    if (now < 0) return true;  // no simulator clock yet
    if (!started) {
      course.start_t_ns = now;
      started = true;
      std::cerr << "flying the course: " << flags.segments << " x 5 m at " << flags.speed_mps << " m/s\n";
    }
    pub.publish(to_msg(course, flags.vehicle, now, seq++));
    return true;
  });
  std::cerr << "stopped after " << seq << " trajectories\n";
  return 0;
}

}  // namespace

void register_fly_command(CLI::App& app) {
  CLI::App* fly = app.add_subcommand(
      "fly", "fly the whole system on a mission (--mission FILE), or drive a live system in place of the planner (course)");
  fly->require_subcommand(0, 1);
  add_fly_mission_options(*fly);
  auto flags = std::make_shared<FlyCourseFlags>();
  CLI::App* course = fly->add_subcommand("course", "publish the fixed course of 5 m segments as the trajectory");
  add_dds_flags(*course, flags->dds);
  course->add_option("--vehicle", flags->vehicle, "vehicle id")->capture_default_str();
  course->add_flag("--use-sim-time", flags->use_sim_time, "stamp with the simulator's clock (rt/clock)");
  course->add_option("--period-s", flags->period_s, "re-send period, s")->check(CLI::Range(0.01, 60.0))->capture_default_str();
  course->add_option("--duration-s", flags->duration_s, "stop after this long (0: until Ctrl-C)")->capture_default_str();
  course->add_option("--segments", flags->segments, "5 m segments")->check(CLI::Range(1, 1000))->capture_default_str();
  course->add_option("--speed-mps", flags->speed_mps, "speed along the course")->check(CLI::Range(0.1, 3.0))->capture_default_str();
  course->add_option("--height-m", flags->height_m, "height above ground")->check(CLI::Range(0.3, 20.0))->capture_default_str();
  course->callback([flags] {
    const int rc = run_fly_course(*flags);
    if (rc != 0) throw CLI::RuntimeError(rc);
  });
}

}  // namespace mav::tools
