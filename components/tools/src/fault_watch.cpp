#include "fault_watch.hpp"

#include <atomic>
#include <cmath>
#include <mutex>

#include "mav_controlPubSubTypes.h"
#include "mav_runtime/pubsub.hpp"
#include "mav_runtime/topics.hpp"
#include "mav_simPubSubTypes.h"
#include "mav_systemPubSubTypes.h"

namespace mav::tools {

struct FaultWatch::State {
  std::atomic<std::int64_t> now_ns{-1};
  mutable std::mutex mutex;
  evaluation::FaultTimeline tl;
};

struct FaultWatch::Subscriptions {
  runtime::Subscriber<msg::GroundTruthPubSubType> truth;
  runtime::Subscriber<msg::HeartbeatPubSubType> beats;
  runtime::Subscriber<msg::AttitudeCommandPubSubType> commands;
  runtime::Subscriber<msg::CollisionEventPubSubType> contacts;
  runtime::Subscriber<msg::InterventionEventPubSubType> interventions;
};

FaultWatch::FaultWatch(runtime::Participant& participant, const std::string& vehicle)
    : state_(std::make_unique<State>()), subs_(std::make_unique<Subscriptions>()) {
  State& s = *state_;
  const auto topic = [&](runtime::Stream stream) { return runtime::topic_name(vehicle, stream); };
  subs_->truth = runtime::make_subscriber<msg::GroundTruthPubSubType>(
      participant, topic(runtime::Stream::kGroundTruth), "truth",
      [&s](const msg::GroundTruth& g, const runtime::ReceiveInfo&) {
        const std::int64_t t = g.header().t_ns();
        if (t <= s.now_ns.load()) return;
        s.now_ns = t;
        if (t % 50'000'000 != 0) return;  // 20 Hz is plenty for braking and hovering
        const auto& v = g.vel_w_mps();
        std::lock_guard<std::mutex> lock(s.mutex);
        s.tl.truth.push_back({t, std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]), g.pilot_in_control()});
      });
  subs_->beats = runtime::make_subscriber<msg::HeartbeatPubSubType>(
      participant, topic(runtime::Stream::kHeartbeat), "status",
      [&s](const msg::Heartbeat& hb, const runtime::ReceiveInfo&) {
        if (hb.state() == msg::COMPONENT_STOPPING) return;
        std::lock_guard<std::mutex> lock(s.mutex);
        s.tl.beats.push_back({s.now_ns.load(), hb.component_name(), hb.uptime_ms()});
      });
  subs_->commands = runtime::make_subscriber<msg::AttitudeCommandPubSubType>(
      participant, topic(runtime::Stream::kAttitudeCommand), "sensor_record",
      [&s](const msg::AttitudeCommand& c, const runtime::ReceiveInfo&) {
        std::lock_guard<std::mutex> lock(s.mutex);
        s.tl.commands.push_back({s.now_ns.load(), c.trajectory_perception_t_ns()});
      });
  subs_->contacts = runtime::make_subscriber<msg::CollisionEventPubSubType>(
      participant, topic(runtime::Stream::kCollision), "event",
      [&s](const msg::CollisionEvent& c, const runtime::ReceiveInfo&) {
        std::lock_guard<std::mutex> lock(s.mutex);
        s.tl.contact_t_ns.push_back(c.header().t_ns());
      });
  subs_->interventions = runtime::make_subscriber<msg::InterventionEventPubSubType>(
      participant, topic(runtime::Stream::kIntervention), "event",
      [&s](const msg::InterventionEvent& e, const runtime::ReceiveInfo&) {
        std::lock_guard<std::mutex> lock(s.mutex);
        s.tl.intervention_t_ns.push_back(e.header().t_ns());
      });
}

FaultWatch::~FaultWatch() = default;

std::int64_t FaultWatch::sim_now_ns() const { return state_->now_ns.load(); }

evaluation::FaultTimeline FaultWatch::timeline() const {
  std::lock_guard<std::mutex> lock(state_->mutex);
  return state_->tl;
}

}  // namespace mav::tools
