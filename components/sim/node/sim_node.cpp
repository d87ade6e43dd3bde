// mav_sim: the simulated airframe and world on the "sim" host. Flies the attitude commands the
// controller publishes through wind among the trees, and publishes the ground truth (200 Hz),
// the simulation clock (rt/clock) and contact events. Realtime mode paces simulated time by the
// wall clock (times a real-time factor); lockstep mode advances a step only when every listed
// component has acknowledged the previous one, so a flight is the same on any machine.
#include <condition_variable>
#include <map>
#include <mutex>
#include <thread>

#include "mav_controlPubSubTypes.h"
#include "mav_runtime/component.hpp"
#include "mav_runtime/paths.hpp"
#include "mav_runtime/pubsub.hpp"
#include "mav_sim/lockstep_ledger.hpp"
#include "mav_simPubSubTypes.h"
#include "rosgraph_msgsPubSubTypes.h"
#include "sim_msgs.hpp"
#include "sim_node_options.hpp"

namespace mav::sim {

namespace {

template <class Array>
void copy3(Array& out, const Eigen::Vector3d& v) {
  out = {v.x(), v.y(), v.z()};
}

std::vector<LedgerTopicCount> to_ledger(const std::vector<msg::TopicCount>& counts) {
  std::vector<LedgerTopicCount> out;
  for (const msg::TopicCount& c : counts) out.push_back({c.topic(), c.count(), c.matched()});
  return out;
}

std::vector<LedgerTopicCount> to_ledger(const std::vector<runtime::LockstepTopicCount>& counts) {
  std::vector<LedgerTopicCount> out;
  for (const runtime::LockstepTopicCount& c : counts) out.push_back({c.topic, c.count, c.matched});
  return out;
}

class SimComponent final : public runtime::Component {
 public:
  explicit SimComponent(runtime::ComponentContext& ctx)
      : ctx_(ctx),
        options_(SimNodeOptions::from_config(ctx.config, runtime::source_dir())),
        sim_(options_.simulation, world::generate_forest(options_.world)),
        ledger_(options_.lockstep_components, ctx.instance_name) {
    if ((options_.mode == "lockstep") != ctx.lockstep) {
      throw config::ConfigError(ctx.config.file(), "mode",
                                ctx.lockstep ? "lockstep (this process runs with --lockstep)"
                                             : "realtime (mode lockstep needs --lockstep on the sim and on every "
                                               "component of the loop)",
                                options_.mode);
    }
    // Lockstep: the truth of step t (and what happened on the way to it) belongs before tick t.
    if (ctx.lockstep) ctx.participant.set_source_clock([this] { return stamp_ns_.load(); });
    contacts_ = &ctx.counters.get("contacts");
    interventions_ = &ctx.counters.get("interventions");
    steps_ = &ctx.counters.get("truth_steps");
    ctx_.log.info() << "world: " << sim_.forest().trees().size() << " trees (" << options_.world.preset << ", seed "
                    << options_.world.seed << "), mode " << options_.mode
                    << (options_.mode == "lockstep" ? "" : ", real-time factor " + std::to_string(options_.real_time_factor));
  }

  void start() override {
    truth_pub_ = runtime::make_publisher<msg::GroundTruthPubSubType>(
        ctx_.participant, ctx_.topic(runtime::Stream::kGroundTruth), "truth");
    clock_pub_ = runtime::make_publisher<rosgraph_msgs::msg::ClockPubSubType>(
        ctx_.participant, ctx_.topic(runtime::Stream::kClock), "state");
    collision_pub_ = runtime::make_publisher<msg::CollisionEventPubSubType>(
        ctx_.participant, ctx_.topic(runtime::Stream::kCollision), "event");
    intervention_pub_ = runtime::make_publisher<msg::InterventionEventPubSubType>(
        ctx_.participant, ctx_.topic(runtime::Stream::kIntervention), "event");
    commands_ = runtime::make_subscriber<msg::AttitudeCommandPubSubType>(
        ctx_.participant, ctx_.topic(runtime::Stream::kAttitudeCommand), "command",
        [this](const msg::AttitudeCommand& c, const runtime::ReceiveInfo&) {
          {
            std::lock_guard<std::mutex> lock(sim_mutex_);
            sim_.submit_command(to_setpoint(c));
          }
          ack_cv_.notify_all();
        },
        [this](const msg::AttitudeCommand& c) -> std::optional<std::string> {
          if (c.vehicle_id() != ctx_.vehicle_id) return "command for vehicle '" + c.vehicle_id() + "'";
          if (auto reason = check_command(to_setpoint(c), options_.simulation.guard)) return to_string(*reason);
          // Stamped by the controller on the simulated clock this node keeps: one from more than
          // 2 s ago or 1 s ahead is no command for now (a faulty peer's; mav fly --garbage
          // found such ones flying the vehicle into the ground).
          std::int64_t now_ns = 0;
          {
            std::lock_guard<std::mutex> lock(sim_mutex_);
            now_ns = sim_.time_ns();
          }
          const std::int64_t t_ns = c.header().t_ns();
          if (t_ns < now_ns - 2'000'000'000LL || t_ns > now_ns + 1'000'000'000LL) {
            return "command stamped " + std::to_string(t_ns) + " ns, simulated time is " + std::to_string(now_ns) + " ns";
          }
          return std::nullopt;
        });
    if (options_.mode == "lockstep") {
      acks_ = runtime::make_subscriber<msg::StepAckPubSubType>(
          ctx_.participant, ctx_.topic(runtime::Stream::kStepAck), "state",
          [this](const msg::StepAck& a, const runtime::ReceiveInfo&) {
            LedgerEntry entry;
            entry.tick_ns = a.header().t_ns();
            entry.sent = to_ledger(a.sent());
            entry.received = to_ledger(a.received());
            {
              std::lock_guard<std::mutex> lock(ack_mutex_);
              ledger_.update(a.component_name(), entry);  // not a component this sim waits for: ignored
            }
            ack_cv_.notify_all();
          });
    }
    worker_ = std::jthread([this](std::stop_token stop) { run(stop); });
  }

  void stop() override {
    worker_.request_stop();
    ack_cv_.notify_all();
    worker_ = {};
  }

  bool finished() const override { return finished_.load(); }

  runtime::Health health() const override {
    std::lock_guard<std::mutex> lock(ack_mutex_);
    if (!waiting_for_.empty()) return {true, "lockstep: waiting: " + waiting_for_};
    return {};
  }

 private:
  void publish_truth(const TruthSample& t) {
    msg::GroundTruth gt;
    gt.vehicle_id(ctx_.vehicle_id);
    gt.header().t_ns(t.t_ns);
    gt.header().seq(seq_++);
    gt.header().frame_id("world");
    copy3(gt.pos_w_m(), t.p_world_m);
    gt.quat_w_b({t.q_world_body.x(), t.q_world_body.y(), t.q_world_body.z(), t.q_world_body.w()});
    copy3(gt.vel_w_mps(), t.v_world_mps);
    copy3(gt.rate_b_radps(), t.omega_body_radps);
    copy3(gt.accel_w_mps2(), t.accel_world_mps2);
    copy3(gt.wind_w_mps(), t.wind_world_mps);
    gt.in_contact(t.in_contact);
    gt.pilot_in_control(t.pilot_in_control);
    truth_pub_.publish(gt);
    steps_->fetch_add(1, std::memory_order_relaxed);
  }

  void publish_clock(std::int64_t t_ns) {
    rosgraph_msgs::msg::Clock clock;
    clock.clock().sec(static_cast<std::int32_t>(t_ns / 1'000'000'000LL));
    clock.clock().nanosec(static_cast<std::uint32_t>(t_ns % 1'000'000'000LL));
    clock_pub_.publish(clock);
  }

  void publish_interventions(const std::vector<InterventionEvent>& events, double total_autonomous_m) {
    for (const auto& e : events) {
      msg::InterventionEvent m;
      m.vehicle_id(ctx_.vehicle_id);
      m.header().t_ns(e.t_ns);
      m.header().seq(intervention_seq_++);
      m.header().frame_id("world");
      copy3(m.pos_w_m(), e.pos_w_m);
      m.speed_mps(e.speed_mps);
      m.reason(e.reason == InterventionReason::kContact     ? msg::INTERVENTION_CONTACT
               : e.reason == InterventionReason::kClearance ? msg::INTERVENTION_CLEARANCE
               : e.reason == InterventionReason::kStuck     ? msg::INTERVENTION_STUCK
                                                            : msg::INTERVENTION_TIME_TO_CONTACT);
      m.obstacle_id(e.obstacle_id);
      m.autonomous_distance_m(e.autonomous_distance_m);
      m.total_autonomous_distance_m(total_autonomous_m);
      m.count(static_cast<std::uint32_t>(interventions_->fetch_add(1) + 1));
      intervention_pub_.publish(m);
      ctx_.log.warn() << "safety pilot takes over (" << to_string(e.reason) << ", "
                      << (e.obstacle_id == world::kGroundId ? std::string("the ground")
                                                            : "tree " + std::to_string(e.obstacle_id))
                      << ") at t = " << 1e-9 * e.t_ns << " s, (" << e.pos_w_m.x() << ", " << e.pos_w_m.y()
                      << ") m, " << e.speed_mps << " m/s, after " << e.autonomous_distance_m << " m autonomous";
    }
  }

  void publish_contacts(const std::vector<ContactEvent>& events) {
    for (const auto& e : events) {
      msg::CollisionEvent c;
      c.vehicle_id(ctx_.vehicle_id);
      c.header().t_ns(e.t_ns);
      c.header().seq(collision_seq_++);
      c.header().frame_id("world");
      copy3(c.pos_w_m(), e.p_world_m);
      c.speed_mps(e.speed_mps);
      c.obstacle_id(e.obstacle_id);
      collision_pub_.publish(c);
      contacts_->fetch_add(1);
      ctx_.log.warn() << "contact with " << (e.obstacle_id == world::kGroundId ? std::string("the ground")
                                                                                : "tree " + std::to_string(e.obstacle_id))
                      << " at t = " << 1e-9 * e.t_ns << " s, (" << e.p_world_m.x() << ", " << e.p_world_m.y() << ", "
                      << e.p_world_m.z() << ") m, " << e.speed_mps << " m/s";
    }
  }

  /// Lockstep: blocks until the ledger says the step at t_ns is finished (t_ns < 0: nothing in
  /// flight), republishing the clock every second so a member that missed it runs its tick.
  /// False when stopping.
  bool wait_for_members(std::int64_t t_ns, std::stop_token& stop) {
    const auto start = std::chrono::steady_clock::now();
    auto last_publish = start;
    std::unique_lock<std::mutex> lock(ack_mutex_);
    while (!stop.stop_requested()) {
      LedgerEntry own;
      const runtime::LockstepCounts counts = ctx_.participant.lockstep_counts();
      own.sent = to_ledger(counts.sent);
      own.received = to_ledger(counts.received);
      ledger_.set_coordinator(own);
      const std::string late = ledger_.waiting_for(t_ns);
      if (late.empty()) {
        waiting_for_.clear();
        return true;
      }
      const auto now = std::chrono::steady_clock::now();
      if (now - start > std::chrono::duration<double>(options_.lockstep_warn_after_s)) {
        if (waiting_for_ != late) ctx_.log.warn() << "lockstep: waiting: " << late;
        waiting_for_ = late;
      }
      if (t_ns >= 0 && now - last_publish > std::chrono::seconds(1)) {
        last_publish = now;
        lock.unlock();
        publish_clock(t_ns);
        lock.lock();
        continue;
      }
      // Commands wake this too (they count); 20 ms bounds the wait on anything else.
      ack_cv_.wait_for(lock, std::chrono::milliseconds(20));
    }
    return false;
  }

  void run(std::stop_token stop) {
    const bool lockstep = options_.mode == "lockstep";
    const auto wall_start = std::chrono::steady_clock::now();
    auto last_progress = wall_start;
    TruthSample truth;
    {
      std::lock_guard<std::mutex> lock(sim_mutex_);
      truth = sim_.truth();
    }
    stamp_ns_ = truth.t_ns;
    // Lockstep: every member heard and matched before the first sample, which would otherwise
    // be lost to a reader that matched later (volatile durability) and waited for for ever.
    if (lockstep && !wait_for_members(-1, stop)) return;
    publish_truth(truth);
    if (lockstep && !wait_for_members(-1, stop)) return;
    publish_clock(truth.t_ns);
    while (!stop.stop_requested()) {
      // Lockstep: every member finished the tick (the controller's command arrived).
      if (lockstep && !wait_for_members(truth.t_ns, stop)) break;
      if (options_.duration_s > 0 && 1e-9 * truth.t_ns >= options_.duration_s) break;
      std::vector<ContactEvent> contacts;
      std::vector<InterventionEvent> interventions;
      double autonomous_m = 0.0;
      {
        std::lock_guard<std::mutex> lock(sim_mutex_);
        truth = sim_.advance();
        contacts = sim_.take_contacts();
        interventions = sim_.take_interventions();
        autonomous_m = sim_.safety_pilot().autonomous_distance_m();
      }
      if (!lockstep) {
        const auto due = wall_start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                          std::chrono::duration<double>(1e-9 * truth.t_ns / options_.real_time_factor));
        std::this_thread::sleep_until(due);
      }
      stamp_ns_ = truth.t_ns;
      publish_truth(truth);
      publish_contacts(contacts);
      publish_interventions(interventions, autonomous_m);
      // Lockstep: the truth reached the sensors before its tick starts.
      if (lockstep && !wait_for_members(-1, stop)) break;
      publish_clock(truth.t_ns);
      const auto now = std::chrono::steady_clock::now();
      if (now - last_progress > std::chrono::seconds(5)) {
        last_progress = now;
        const double wall_s = std::chrono::duration<double>(now - wall_start).count();
        ctx_.log.info() << "t = " << 1e-9 * truth.t_ns << " s simulated in " << wall_s << " s (x"
                        << 1e-9 * truth.t_ns / wall_s << "), position (" << truth.p_world_m.x() << ", "
                        << truth.p_world_m.y() << ", " << truth.p_world_m.z() << ") m, " << contacts_->load()
                        << " contacts";
      }
    }
    if (options_.duration_s > 0 && 1e-9 * truth.t_ns >= options_.duration_s) {
      ctx_.log.info() << "simulated " << options_.duration_s << " s: done";
      finished_ = true;
    }
  }

  runtime::ComponentContext& ctx_;
  SimNodeOptions options_;
  std::mutex sim_mutex_;
  Simulation sim_;
  mutable std::mutex ack_mutex_;
  std::condition_variable ack_cv_;
  LockstepLedger ledger_;          // guarded by ack_mutex_
  std::string waiting_for_;        // guarded by ack_mutex_
  std::atomic<std::int64_t> stamp_ns_{0};  // lockstep: the step the samples being written belong to
  runtime::Publisher<msg::GroundTruthPubSubType> truth_pub_;
  runtime::Publisher<rosgraph_msgs::msg::ClockPubSubType> clock_pub_;
  runtime::Publisher<msg::CollisionEventPubSubType> collision_pub_;
  runtime::Publisher<msg::InterventionEventPubSubType> intervention_pub_;
  std::uint32_t intervention_seq_ = 0;
  std::atomic<std::uint64_t>* interventions_ = nullptr;
  runtime::Subscriber<msg::AttitudeCommandPubSubType> commands_;
  runtime::Subscriber<msg::StepAckPubSubType> acks_;
  std::atomic<std::uint64_t>* contacts_ = nullptr;
  std::atomic<std::uint64_t>* steps_ = nullptr;
  std::uint32_t seq_ = 0;
  std::uint32_t collision_seq_ = 0;
  std::atomic<bool> finished_{false};
  std::jthread worker_;
};

}  // namespace

}  // namespace mav::sim

int main(int argc, char** argv) {
  mav::runtime::ComponentSpec spec;
  spec.name = "sim";
  spec.summary = "mav_sim: forest world, wind and quad-rotor physics; ground truth, clock, contacts";
  spec.lockstep_coordinator = true;
  spec.create = [](mav::runtime::ComponentContext& ctx) -> std::unique_ptr<mav::runtime::Component> {
    return std::make_unique<mav::sim::SimComponent>(ctx);
  };
  return mav::runtime::run_component(argc, argv, spec);
}
