// mav_controller: the vehicle's trajectory-tracking controller (seed Sec. V-A, V-C). Pure pursuit
// on the planner's latest trajectory, LQR on the learned model with the online wind bias as
// feed-forward, at the model's rate; brakes and hovers when the trajectory or the state goes
// stale (link loss, planner gone) and resumes on a new trajectory. Publishes the attitude command
// and the wind estimate; optionally logs the flight for `mav sysid` / `mav eval wind`.
#include <cmath>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>

#include "controller_msgs.hpp"
#include "controller_node_options.hpp"
#include "mav_controlPubSubTypes.h"
#include "mav_controller/flight_log.hpp"
#include "mav_planningPubSubTypes.h"
#include "mav_runtime/component.hpp"
#include "mav_runtime/paths.hpp"
#include "mav_runtime/pubsub.hpp"
#include "mav_runtime/validators.hpp"
#include "mav_statePubSubTypes.h"

namespace mav::controller {

namespace {

template <class Array>
bool finite(const Array& a) {
  for (const double v : a) {
    if (!std::isfinite(v)) return false;
  }
  return true;
}

msg::AttitudeCommand to_msg(const AttitudeCommandOut& c, const std::string& vehicle, std::uint32_t seq) {
  msg::AttitudeCommand m;
  m.vehicle_id(vehicle);
  m.header().t_ns(c.t_ns);
  m.header().seq(seq);
  m.header().frame_id("body");
  m.roll_rad(c.roll_rad);
  m.pitch_rad(c.pitch_rad);
  m.yaw_mode(static_cast<msg::YawMode>(c.yaw_mode));
  m.yaw_rad(c.yaw_rad);
  m.yaw_rate_radps(c.yaw_rate_radps);
  m.vertical_mode(static_cast<msg::VerticalMode>(c.vertical_mode));
  m.climb_rate_mps(c.climb_rate_mps);
  m.thrust_normalised(c.thrust_normalised);
  return m;
}

msg::WindEstimate to_msg(const WindEstimateOut& w, std::int64_t t_ns, const std::string& vehicle, std::uint32_t seq) {
  msg::WindEstimate m;
  m.vehicle_id(vehicle);
  m.header().t_ns(t_ns);
  m.header().seq(seq);
  m.header().frame_id("world");
  for (int i = 0; i < kStateDim; ++i) {
    m.bias()[i] = w.bias(i);
    m.error_variance()[i] = w.error_variance(i);
  }
  m.window_size(w.window_size);
  m.applied(w.applied);
  return m;
}

/// The controller with the model file's name on every refusal, so a bad model stops start-up
/// with one clear line (exit status 2).
std::unique_ptr<Controller> make_controller(const ControllerNodeOptions& o) {
  const LinearModel model = LinearModel::load_yaml(o.model_file);
  try {
    return std::make_unique<Controller>(model, o.controller);
  } catch (const config::ConfigError&) {
    throw;
  } catch (const std::exception& e) {
    throw config::ConfigError(o.model_file, "A, B", "a model whose LQR closed loop A - BK is stable", e.what());
  }
}

class ControllerComponent final : public runtime::Component {
 public:
  explicit ControllerComponent(runtime::ComponentContext& ctx)
      : ctx_(ctx),
        options_(ControllerNodeOptions::from_config(ctx.config, runtime::source_dir())),
        controller_(make_controller(options_)),
        period_ns_(static_cast<std::int64_t>(std::llround(controller_->model().dt_s * 1e9))),
        rejected_trajectories_(ctx.counters.get("trajectory.rejected_by_check")),
        rejected_states_(ctx.counters.get("state.rejected_by_controller")),
        failsafe_entries_(ctx.counters.get("failsafe.entries")),
        steps_(ctx.counters.get("control_steps")),
        revisions_(ctx.counters.get("control_revisions")) {
    if (!options_.flight_log_csv.empty()) log_ = std::make_unique<FlightLogWriter>(options_.flight_log_csv);
    ctx_.log.info() << "model " << options_.model_file << " (dt " << controller_->model().dt_s
                    << " s), LQR closed-loop spectral radius " << controller_->lqr().spectral_radius << ", lookahead "
                    << options_.controller.lookahead_m << " m, wind correction "
                    << (options_.controller.wind_correction ? "on" : "off")
                    << (log_ ? ", flight log " + options_.flight_log_csv : "");
    // A model learned by an older sysid carries position coefficients; it is flown without them
    // (Controller, LinearModel::position_invariant), re-identifying gives consistent calm-air stats.
    const double coupling = LinearModel::load_yaml(options_.model_file).position_coupling();
    if (coupling > 0.0)
      ctx_.log.warn() << "model " << options_.model_file << ": A has position coefficients (largest " << coupling
                      << "), flown position-invariant; re-identify it with mav sysid";
  }

  void start() override {
    command_pub_ = runtime::make_publisher<msg::AttitudeCommandPubSubType>(
        ctx_.participant, ctx_.topic(runtime::Stream::kAttitudeCommand), "command");
    wind_pub_ = runtime::make_publisher<msg::WindEstimatePubSubType>(
        ctx_.participant, ctx_.topic(runtime::Stream::kWindEstimate), "state");
    states_ = runtime::make_subscriber<msg::VehicleStatePubSubType>(
        ctx_.participant, ctx_.topic(runtime::Stream::kState), "state",
        [this](const msg::VehicleState& m, const runtime::ReceiveInfo&) {
          bool revise = false;
          {
            std::lock_guard<std::mutex> lock(mutex_);
            if (controller_->on_state(from_msg(m)) != StateUpdateStatus::kOk) ++rejected_states_;
            revise = revision_wanted() && controller_->revision_due();
          }
          // A trajectory that came in the same simulated instant as the last command (the sim
          // clock moves in 5 ms steps) could not be flown then; the next state comes after the
          // clock moved on (~10 % of the plans waited a whole grid step without this).
          if (revise) revision(ctx_.clock.now_ns());
        },
        [this](const msg::VehicleState& m) -> std::optional<std::string> {
          if (m.vehicle_id() != ctx_.vehicle_id) return "state of vehicle '" + m.vehicle_id() + "'";
          if (!finite(m.pos_w_m()) || !finite(m.vel_w_mps()) || !std::isfinite(m.yaw_rad())) return "non-finite state";
          // No more than 10 s ahead of the last: one state decades ahead, once taken, would make
          // every true one "out of order" and freeze the controller on it (mav fly --garbage).
          return state_order_.check(m.header().t_ns());
        });
    trajectories_ = runtime::make_subscriber<msg::TrajectoryPubSubType>(
        ctx_.participant, ctx_.topic(runtime::Stream::kTrajectory), "command",
        [this](const msg::Trajectory& m, const runtime::ReceiveInfo&) {
          bool accepted = false;
          {
            std::lock_guard<std::mutex> lock(mutex_);
            const TrajectoryCheck check = controller_->on_trajectory(from_msg(m));
            accepted = check.ok();
            if (accepted) {
              accepted_perception_t_ns_ = m.perception_t_ns();
            } else {
              ++rejected_trajectories_;
              ctx_.log.warn() << "trajectory " << m.header().seq() << " refused (" << to_string(check.reason)
                              << "): " << check.detail << "; keeping the last good one";
            }
          }
          // Realtime: fly it now rather than at the next grid step (lockstep: at the tick).
          if (accepted && revision_wanted()) revision(ctx_.clock.now_ns());
        },
        [this](const msg::Trajectory& m) -> std::optional<std::string> {
          if (m.vehicle_id() != ctx_.vehicle_id) return "trajectory of vehicle '" + m.vehicle_id() + "'";
          // The check refuses a stamp not after the last accepted one; one from the future,
          // accepted, would make every true trajectory after it "stale".
          return runtime::check_not_ahead(m.header().t_ns(), ctx_.clock.now_ns(), 5'000'000'000LL);
        });
    // Lockstep: the control step runs at the simulator's ticks (on_lockstep_tick), after the
    // tick's states and trajectories arrived; otherwise on its own thread on the component clock.
    if (!ctx_.lockstep) loop_ = std::jthread([this](std::stop_token stop) { control_loop(stop); });
  }

  void on_lockstep_tick(std::int64_t t_ns) override {
    if (next_ns_ < 0) next_ns_ = t_ns;
    if (t_ns >= next_ns_) {
      control_step(t_ns);
    } else if (options_.controller.revise_on_trajectory) {
      revision(t_ns);  // sends only for a trajectory that arrived since the last command
    }
  }

  void stop() override {
    ctx_.clock.interrupt();
    loop_ = {};
    states_.reset();
    trajectories_.reset();
    if (pending_row_) {  // the last interval, as far as it was flown
      std::lock_guard<std::mutex> lock(mutex_);
      pending_row_->u = controller_->credited_input();
      write_row(*pending_row_);
      pending_row_.reset();
    }
    if (log_) log_->flush();  // SIGTERM/SIGINT: every row flown is on disk before the exit
  }

  runtime::Health health() const override {
    std::lock_guard<std::mutex> lock(mutex_);
    switch (controller_->mode()) {
      case ControllerMode::kTracking: return {};
      case ControllerMode::kNoState: return {true, "no fresh vehicle state: level hover"};
      case ControllerMode::kBraking: return {true, "failsafe: no valid trajectory, braking"};
      case ControllerMode::kHolding: return {true, "failsafe: no valid trajectory, holding position"};
    }
    return {};
  }

 private:
  void control_loop(std::stop_token stop) {
    next_ns_ = ctx_.clock.now_ns();
    while (!stop.stop_requested()) {
      if (!ctx_.clock.sleep_until_ns(next_ns_)) break;
      control_step(ctx_.clock.now_ns());
    }
  }

  /// One step on the model's grid at `now`: the command and the wind estimate.
  void control_step(std::int64_t now) {
    // After a stall (a paused sim clock) skip to now, never burst.
    next_ns_ += period_ns_;
    if (next_ns_ <= now) next_ns_ = now + period_ns_;
    std::lock_guard<std::mutex> sending(send_mutex_);  // commands leave in the order computed
    ControlOutput out;
    std::int64_t perception_t_ns = 0;
    InputVector credited = InputVector::Zero();
    {
      std::lock_guard<std::mutex> lock(mutex_);
      credited = controller_->credited_input();  // the interval that ends now, revisions included
      out = controller_->step(now);
      if (out.mode == ControllerMode::kTracking) perception_t_ns = accepted_perception_t_ns_;
    }
    if (!out.step_accepted) return;
    ++steps_;
    send(out, perception_t_ns);
    wind_pub_.publish(to_msg(out.wind, now, ctx_.vehicle_id, seq_ - 1));
    // A row is written when its interval is over, with the input the model is credited with for
    // it (a revision changed what was flown after the row's step).
    if (pending_row_) {
      pending_row_->u = credited;
      write_row(*pending_row_);
    }
    pending_row_.reset();
    if (log_ && out.mode != ControllerMode::kNoState) pending_row_ = FlightSample{now, out.x, out.u_world};
  }

  void write_row(const FlightSample& row) {
    if (log_ && !log_->append(row)) {
      ctx_.log.error() << "flight log " << log_->path() << ": write failed, logging stopped";
      log_.reset();
    }
  }

  /// Realtime revisions: from the callbacks (lockstep revises at its ticks).
  bool revision_wanted() const { return !ctx_.lockstep && options_.controller.revise_on_trajectory; }

  /// A new trajectory between two grid steps, flown at once (Controller::revise).
  void revision(std::int64_t now) {
    std::lock_guard<std::mutex> sending(send_mutex_);
    ControlOutput out;
    std::int64_t perception_t_ns = 0;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      out = controller_->revise(now);
      if (!out.step_accepted) return;
      perception_t_ns = accepted_perception_t_ns_;
    }
    ++revisions_;
    send(out, perception_t_ns);
  }

  /// The command of a step or revision, with the perception stamp of the trajectory it flies.
  void send(const ControlOutput& out, std::int64_t perception_t_ns) {
    msg::AttitudeCommand command = to_msg(out.command, ctx_.vehicle_id, seq_);
    command.trajectory_perception_t_ns(perception_t_ns);
    command_pub_.publish(command);
    ++seq_;
    if (out.mode != previous_mode_) {
      const bool failsafe = out.mode == ControllerMode::kBraking || out.mode == ControllerMode::kHolding;
      if (failsafe && (previous_mode_ == ControllerMode::kTracking || previous_mode_ == ControllerMode::kNoState))
        ++failsafe_entries_;
      if (failsafe) {
        ctx_.log.warn() << "mode " << to_string(previous_mode_) << " -> " << to_string(out.mode);
      } else {
        ctx_.log.info() << "mode " << to_string(previous_mode_) << " -> " << to_string(out.mode);
      }
      previous_mode_ = out.mode;
    }
  }

  runtime::ComponentContext& ctx_;
  ControllerNodeOptions options_;
  mutable std::mutex mutex_;  // the controller and the perception stamps
  std::mutex send_mutex_;     // taken before mutex_: a step or revision computes and sends as one
  std::unique_ptr<Controller> controller_;
  std::int64_t period_ns_;
  std::atomic<std::uint64_t>& rejected_trajectories_;
  std::atomic<std::uint64_t>& rejected_states_;
  runtime::StampOrder state_order_{10'000'000'000, 20, runtime::StampOrder::Repeat::kAccept};
  std::atomic<std::uint64_t>& failsafe_entries_;
  std::atomic<std::uint64_t>& steps_;
  std::atomic<std::uint64_t>& revisions_;
  std::unique_ptr<FlightLogWriter> log_;
  std::optional<FlightSample> pending_row_;  // the last step's row, until its interval is over
  std::uint32_t seq_ = 0;
  std::int64_t next_ns_ = -1;  // the next step on the model's grid (control thread or lockstep tick)
  ControllerMode previous_mode_ = ControllerMode::kNoState;
  std::int64_t accepted_perception_t_ns_ = 0;  // guarded by mutex_: the latency chain's last link
  runtime::Publisher<msg::AttitudeCommandPubSubType> command_pub_;
  runtime::Publisher<msg::WindEstimatePubSubType> wind_pub_;
  runtime::Subscriber<msg::VehicleStatePubSubType> states_;
  runtime::Subscriber<msg::TrajectoryPubSubType> trajectories_;
  std::jthread loop_;
};

}  // namespace

}  // namespace mav::controller

int main(int argc, char** argv) {
  mav::runtime::ComponentSpec spec;
  spec.name = "controller";
  spec.summary =
      "mav_controller: pure pursuit + LQR on the learned model with online wind bias; brakes and hovers without a "
      "trajectory";
  spec.create = [](mav::runtime::ComponentContext& ctx) -> std::unique_ptr<mav::runtime::Component> {
    return std::make_unique<mav::controller::ControllerComponent>(ctx);
  };
  return mav::runtime::run_component(argc, argv, spec);
}
