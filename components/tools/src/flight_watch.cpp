#include "flight_watch.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <deque>
#include <optional>
#include <set>

#include <opencv2/core.hpp>

#include "mav_controlPubSubTypes.h"
#include "mav_msgconv/depth_map_conversions.hpp"
#include "mav_msgconv/sensor_conversions.hpp"
#include "mav_sim/inner_loop.hpp"
#include "mav_mappingPubSubTypes.h"
#include "mav_perceptionPubSubTypes.h"
#include "mav_planningPubSubTypes.h"
#include "mav_runtime/pubsub.hpp"
#include "mav_runtime/topics.hpp"
#include "mav_runtime/validators.hpp"
#include "mav_simPubSubTypes.h"
#include "mav_statePubSubTypes.h"
#include "mav_systemPubSubTypes.h"
#include "sensor_msgsPubSubTypes.h"

namespace mav::tools {

namespace {

template <class A>
bool finite3(const A& v) {
  return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]);
}

const char* state_name(msg::ComponentState s) {
  switch (s) {
    case msg::COMPONENT_STARTING: return "starting";
    case msg::COMPONENT_RUNNING: return "running";
    case msg::COMPONENT_DEGRADED: return "DEGRADED";
    case msg::COMPONENT_STOPPING: return "stopping";
  }
  return "?";
}

}  // namespace

struct FlightWatch::State {
  explicit State(FlightFramesOptions o) : frames(o) {}
  mutable std::mutex mutex;
  std::int64_t t_ns = -1, start_t_ns = -1;
  bool have_pos = false;
  bool flying_plan = false;  // the latest attitude command flies a trajectory
  Result r;
  evaluation::SimWallMap sim_wall{10.0};
  // Simulated time against this process's wall clock at reception: the real-time factor even
  // when the source stamps are simulated time (lockstep).
  evaluation::SimWallMap sim_received{10.0};
  evaluation::PipelineLatency latency;
  FlightFrames frames;
  // Truth (t, x, y, yaw) of the last seconds, to compare the state estimate at its own stamp.
  std::deque<std::array<double, 4>> recent_truth;
  std::optional<Eigen::Vector2d> truth_origin_xy;
  double next_drift_t_s = 0.0;
  std::set<std::string> components;
  // The truth in order, no more than a second ahead of the last (StampOrder re-anchors on a run).
  runtime::StampOrder truth_order{1'000'000'000};

  /// An event of the simulator's (contact, intervention) stamped within a second of its truth.
  bool event_in_time(std::int64_t event_t_ns) const {
    return start_t_ns >= 0 && event_t_ns >= start_t_ns && event_t_ns <= t_ns + 1'000'000'000;
  }
};

struct FlightWatch::Subscriptions {
  runtime::Subscriber<msg::GroundTruthPubSubType> truth;
  runtime::Subscriber<msg::CollisionEventPubSubType> contacts;
  runtime::Subscriber<msg::InterventionEventPubSubType> interventions;
  runtime::Subscriber<msg::HeartbeatPubSubType> health;
  runtime::Subscriber<sensor_msgs::msg::CompressedImagePubSubType> video;
  runtime::Subscriber<sensor_msgs::msg::ImagePubSubType> true_depth;
  runtime::Subscriber<msg::VoPosePubSubType> vo;
  runtime::Subscriber<msg::DepthMapPubSubType> depth;
  runtime::Subscriber<msg::ObstacleMapPubSubType> map;
  runtime::Subscriber<msg::TrajectoryPubSubType> plan;
  runtime::Subscriber<msg::AttitudeCommandPubSubType> command;
  runtime::Subscriber<msg::VehicleStatePubSubType> state;
};

FlightWatch::FlightWatch(runtime::Participant& participant, const std::string& vehicle, FlightFramesOptions frames,
                         std::vector<std::string> components)
    : state_(std::make_unique<State>(frames)), subs_(std::make_unique<Subscriptions>()) {
  State& s = *state_;
  s.components = std::set<std::string>(components.begin(), components.end());
  const auto topic = [&](runtime::Stream stream) { return runtime::topic_name(vehicle, stream); };
  using evaluation::PipelineStage;
  const auto stage = [&s](PipelineStage st, std::int64_t frame_t_ns, const runtime::ReceiveInfo& info) {
    std::lock_guard<std::mutex> lock(s.mutex);
    s.latency.on_stage(st, frame_t_ns, info.source_t_ns);
  };

  subs_->truth = runtime::make_subscriber<msg::GroundTruthPubSubType>(
      participant, topic(runtime::Stream::kGroundTruth), "truth",
      [&s, vehicle](const msg::GroundTruth& g, const runtime::ReceiveInfo& info) {
        std::lock_guard<std::mutex> lock(s.mutex);
        if (g.vehicle_id() != vehicle || !finite3(g.pos_w_m()) || !std::isfinite(g.quat_w_b()[3]) ||
            s.truth_order.check(g.header().t_ns())) {
          ++s.r.rejected_samples;
          return;
        }
        const Eigen::Vector2d xy(g.pos_w_m()[0], g.pos_w_m()[1]);
        if (s.start_t_ns < 0) {
          s.start_t_ns = g.header().t_ns();
          s.r.first_xy = xy;
        }
        s.t_ns = g.header().t_ns();
        s.sim_wall.add(g.header().t_ns(), info.source_t_ns);
        s.sim_received.add(g.header().t_ns(), info.receive_t_ns);
        if (s.have_pos) {
          const double step = (xy - s.r.last_xy).norm();
          s.r.progress.distance_m += step;
          if (!g.pilot_in_control()) {
            s.r.progress.autonomous_m += step;
            if (!s.flying_plan) s.r.progress.without_plan_m += step;
          }
        }
        if (s.r.path.empty() || (xy - s.r.path.back()).norm() >= 0.25) s.r.path.push_back(xy);
        const auto& q = g.quat_w_b();  // (x, y, z, w)
        const double yaw = sim::yaw_of(Eigen::Quaterniond(q[3], q[0], q[1], q[2]));
        if (g.header().t_ns() % 100'000'000 == 0) {
          s.r.truth_10hz.push_back({1e-9 * static_cast<double>(g.header().t_ns()), g.pos_w_m()[0], g.pos_w_m()[1],
                                    g.pos_w_m()[2], yaw, g.pilot_in_control()});
        }
        if (!s.truth_origin_xy) s.truth_origin_xy = xy;
        s.recent_truth.push_back({1e-9 * static_cast<double>(g.header().t_ns()), xy.x(), xy.y(), yaw});
        while (s.recent_truth.size() > 1000) s.recent_truth.pop_front();  // 5 s at 200 Hz
        s.r.last_xy = xy;
        s.have_pos = true;
      });
  subs_->contacts = runtime::make_subscriber<msg::CollisionEventPubSubType>(
      participant, topic(runtime::Stream::kCollision), "event",
      [&s, vehicle](const msg::CollisionEvent& c, const runtime::ReceiveInfo&) {
        std::lock_guard<std::mutex> lock(s.mutex);
        if (c.vehicle_id() != vehicle || !finite3(c.pos_w_m()) || !std::isfinite(c.speed_mps()) ||
            !s.event_in_time(c.header().t_ns())) {
          ++s.r.rejected_samples;
          return;
        }
        s.r.contacts.push_back({c.header().t_ns(), Eigen::Vector2d(c.pos_w_m()[0], c.pos_w_m()[1]), c.speed_mps(),
                                s.r.progress.distance_m});
      });
  subs_->interventions = runtime::make_subscriber<msg::InterventionEventPubSubType>(
      participant, topic(runtime::Stream::kIntervention), "event",
      [&s, vehicle](const msg::InterventionEvent& e, const runtime::ReceiveInfo&) {
        std::lock_guard<std::mutex> lock(s.mutex);
        if (e.vehicle_id() != vehicle || !finite3(e.pos_w_m()) || !std::isfinite(e.speed_mps()) ||
            !std::isfinite(e.autonomous_distance_m()) || !s.event_in_time(e.header().t_ns())) {
          ++s.r.rejected_samples;
          return;
        }
        const char* reason = e.reason() == msg::INTERVENTION_CONTACT     ? "contact"
                             : e.reason() == msg::INTERVENTION_CLEARANCE ? "clearance"
                             : e.reason() == msg::INTERVENTION_STUCK     ? "stuck"
                                                                         : "time_to_contact";
        s.r.interventions.push_back({e.header().t_ns(), Eigen::Vector2d(e.pos_w_m()[0], e.pos_w_m()[1]),
                                     e.speed_mps(), reason, e.autonomous_distance_m()});
      });
  subs_->health = runtime::make_subscriber<msg::HeartbeatPubSubType>(
      participant, topic(runtime::Stream::kHeartbeat), "status",
      [&s, vehicle](const msg::Heartbeat& hb, const runtime::ReceiveInfo&) {
        std::lock_guard<std::mutex> lock(s.mutex);
        if (hb.vehicle_id() != vehicle || (!s.components.empty() && !s.components.count(hb.component_name())) ||
            !std::isfinite(hb.cpu_percent())) {
          ++s.r.rejected_samples;
          return;
        }
        if (hb.state() == msg::COMPONENT_STOPPING) return;  // the flight's end, not its health
        ComponentHealth& h = s.r.health[hb.component_name()];
        h.state = state_name(hb.state());
        h.cpu_percent = hb.cpu_percent();
        if (hb.state() == msg::COMPONENT_RUNNING || hb.state() == msg::COMPONENT_DEGRADED) {
          h.cpu_sum += hb.cpu_percent();
          h.cpu_max = std::max<double>(h.cpu_max, hb.cpu_percent());
          ++h.beats;
        }
        h.peak_rss_bytes = std::max(h.peak_rss_bytes, hb.rss_bytes());
        h.detail = hb.detail();
        for (const msg::Counter& c : hb.counters()) h.counters[c.name()] = c.value();
      });

  // The pipeline, frame by frame. Every camera frame must be seen for the drop count: a deep
  // best-effort reader (sensor_record) on the video, the others small or at most 15 Hz.
  subs_->video = runtime::make_subscriber<sensor_msgs::msg::CompressedImagePubSubType>(
      participant, topic(runtime::Stream::kFrontCompressed), "sensor_record",
      [&s](const sensor_msgs::msg::CompressedImage& m, const runtime::ReceiveInfo& info) {
        const std::int64_t t = msgconv::stamp_ns(m.header().stamp());
        std::lock_guard<std::mutex> lock(s.mutex);
        const std::optional<std::int64_t> capture = s.sim_wall.wall_at(t);
        if (!capture) return;  // before the first truth: no capture time
        s.latency.on_capture(t, *capture);
        s.latency.on_stage(evaluation::PipelineStage::kCamera, t, info.source_t_ns);
        if (s.frames.wants(t)) s.frames.on_jpeg(t, m.data());
      });
  subs_->true_depth = runtime::make_subscriber<sensor_msgs::msg::ImagePubSubType>(
      participant, topic(runtime::Stream::kTrueDepth), "sensor",
      [&s](const sensor_msgs::msg::Image& m, const runtime::ReceiveInfo&) {
        if (runtime::check_image(m)) return;
        const std::int64_t t = msgconv::stamp_ns(m.header().stamp());
        std::lock_guard<std::mutex> lock(s.mutex);
        if (!s.frames.wants(t)) return;  // most frames: no conversion
        msgconv::ImageResult depth = msgconv::to_gray_or_float(m);  // 16UC1 mm (or 32FC1 m) to metres
        if (!depth.ok() || depth.image.type() != CV_32FC1) return;
        s.frames.on_true_depth(t, std::move(depth.image));
      });
  subs_->vo = runtime::make_subscriber<msg::VoPosePubSubType>(
      participant, topic(runtime::Stream::kVoPose), "sensor_record",
      [stage](const msg::VoPose& m, const runtime::ReceiveInfo& info) {
        stage(PipelineStage::kVo, m.header().t_ns(), info);
      });
  subs_->depth = runtime::make_subscriber<msg::DepthMapPubSubType>(
      participant, topic(runtime::Stream::kDepthMap), "bulk",  // ~0.6 MB: best effort loses fragments
      [&s](const msg::DepthMap& m, const runtime::ReceiveInfo& info) {
        std::lock_guard<std::mutex> lock(s.mutex);
        s.latency.on_stage(PipelineStage::kDepth, m.header().t_ns(), info.source_t_ns);
        if (msgconv::check_depth_pixels(m)) return;
        const msgconv::DenseDepth dense = msgconv::to_dense_depth(m);
        s.frames.on_depth_map(m.keyframe_t_ns(), static_cast<int>(m.width()), static_cast<int>(m.height()),
                              dense.inv_depth_per_m.ptr<float>());
      });
  subs_->map = runtime::make_subscriber<msg::ObstacleMapPubSubType>(
      participant, topic(runtime::Stream::kObstacleMap), "sensor_record",
      [stage](const msg::ObstacleMap& m, const runtime::ReceiveInfo& info) {
        stage(PipelineStage::kMap, m.header().t_ns(), info);
      });
  subs_->plan = runtime::make_subscriber<msg::TrajectoryPubSubType>(
      participant, topic(runtime::Stream::kTrajectory), "sensor_record",
      [stage](const msg::Trajectory& m, const runtime::ReceiveInfo& info) {
        if (m.perception_t_ns() > 0) stage(PipelineStage::kPlan, m.perception_t_ns(), info);
      });
  subs_->state = runtime::make_subscriber<msg::VehicleStatePubSubType>(
      participant, topic(runtime::Stream::kState), "state",
      [&s](const msg::VehicleState& m, const runtime::ReceiveInfo&) {
        if (!m.valid()) return;
        const double t = 1e-9 * static_cast<double>(m.header().t_ns());
        std::lock_guard<std::mutex> lock(s.mutex);
        if (t < s.next_drift_t_s || !s.truth_origin_xy) return;
        for (auto it = s.recent_truth.rbegin(); it != s.recent_truth.rend(); ++it) {
          if (std::abs((*it)[0] - t) > 0.003) continue;  // the truth sample of its stamp (200 Hz)
          const Eigen::Vector2d truth_xy = Eigen::Vector2d((*it)[1], (*it)[2]) - *s.truth_origin_xy;
          const Eigen::Vector2d est_xy(m.pos_w_m()[0], m.pos_w_m()[1]);
          s.r.drift.t_s.push_back(t);
          s.r.drift.position_error_m.push_back((est_xy - truth_xy).norm());
          s.r.drift.yaw_error_rad.push_back(std::remainder(m.yaw_rad() - (*it)[3], 2.0 * M_PI));
          s.next_drift_t_s = t + 1.0;
          break;
        }
      });
  subs_->command = runtime::make_subscriber<msg::AttitudeCommandPubSubType>(
      participant, topic(runtime::Stream::kAttitudeCommand), "sensor_record",
      [stage, &s, vehicle](const msg::AttitudeCommand& m, const runtime::ReceiveInfo& info) {
        if (m.vehicle_id() == vehicle) {
          std::lock_guard<std::mutex> lock(s.mutex);
          s.flying_plan = m.trajectory_perception_t_ns() > 0;
        }
        if (m.trajectory_perception_t_ns() > 0) stage(PipelineStage::kCommand, m.trajectory_perception_t_ns(), info);
      });
}

FlightWatch::~FlightWatch() = default;

FlightProgress FlightWatch::progress() const {
  std::lock_guard<std::mutex> lock(state_->mutex);
  FlightProgress p = state_->r.progress;
  p.sim_s = state_->start_t_ns < 0 ? 0.0 : 1e-9 * static_cast<double>(state_->t_ns - state_->start_t_ns);
  p.interventions = state_->r.interventions.size();
  p.contacts = state_->r.contacts.size();
  p.have_truth = state_->start_t_ns >= 0;
  return p;
}

FlightWatch::Result FlightWatch::finish() {
  const FlightProgress p = progress();
  subs_.reset();  // no callback runs after this
  State& s = *state_;
  Result r = std::move(s.r);
  r.progress = p;
  r.pipeline = s.latency.figures(1.0);
  r.realtime_factor = s.sim_received.realtime_factor();
  r.frames = s.frames.frames();
  return r;
}

}  // namespace mav::tools
