#include "mav_sim/safety_pilot.hpp"

#include <algorithm>
#include <cmath>

#include "mav_sim/inner_loop.hpp"
#include "mav_sim/simulation.hpp"
#include "options_check.hpp"

namespace mav::sim {

namespace {

const char* const kOptionsName = "sim::SafetyPilotOptions";
/// The pilot's idea of gravity for turning an acceleration into a tilt (it does not know the
/// airframe's parameters; the PD loop absorbs the difference).
constexpr double kGravityMps2 = 9.81;
/// Below this horizontal speed there is no approach direction to reverse: the pilot backs off
/// directly away from the nearest surface instead.
constexpr double kMinApproachSpeedMps = 0.05;

double seconds(std::int64_t t_ns) { return 1e-9 * static_cast<double>(t_ns); }

}  // namespace

void SafetyPilotOptions::validate() const {
  detail::check_above(kOptionsName, "time_to_contact_s", time_to_contact_s, 0.0, 10.0);
  detail::check_above(kOptionsName, "prediction_step_s", prediction_step_s, 0.0, 1.0);
  detail::check(prediction_step_s <= time_to_contact_s, kOptionsName, "prediction_step_s",
                "at most time_to_contact_s (" + detail::number_text(time_to_contact_s) + ")", prediction_step_s);
  detail::check_in(kOptionsName, "min_clearance_m", min_clearance_m, 0.0, 5.0);
  detail::check_in(kOptionsName, "back_off_m", back_off_m, 0.0, 20.0);
  detail::check_in(kOptionsName, "min_height_agl_m", min_height_agl_m, 0.0, 50.0);
  detail::check_above(kOptionsName, "settle_position_m", settle_position_m, 0.0, 5.0);
  detail::check_above(kOptionsName, "settle_speed_mps", settle_speed_mps, 0.0, 5.0);
  detail::check_above(kOptionsName, "max_takeover_s", max_takeover_s, 0.0, 600.0);
  detail::check_in(kOptionsName, "cooldown_s", cooldown_s, 0.0, 60.0);
  detail::check_in(kOptionsName, "stuck_after_s", stuck_after_s, 0.0, 3600.0);
  detail::check_above(kOptionsName, "stuck_radius_m", stuck_radius_m, 0.0, 100.0);
  detail::check_above(kOptionsName, "position_gain_per_s2", position_gain_per_s2, 0.0, 50.0);
  detail::check_above(kOptionsName, "velocity_gain_per_s", velocity_gain_per_s, 0.0, 50.0);
  detail::check_above(kOptionsName, "max_tilt_rad", max_tilt_rad, 0.0, 1.4);
  detail::check_above(kOptionsName, "climb_gain_per_s", climb_gain_per_s, 0.0, 20.0);
  detail::check_above(kOptionsName, "max_climb_rate_mps", max_climb_rate_mps, 0.0, 10.0);
}

SafetyPilotOptions SafetyPilotOptions::from_config(const config::Node& node) {
  SafetyPilotOptions o;
  if (node.is_null()) return o;
  node.reject_unknown_keys({"enabled", "time_to_contact_s", "prediction_step_s", "min_clearance_m", "back_off_m",
                            "min_height_agl_m", "settle_position_m", "settle_speed_mps", "max_takeover_s",
                            "cooldown_s", "position_gain_per_s2", "velocity_gain_per_s", "max_tilt_rad",
                            "climb_gain_per_s", "max_climb_rate_mps", "stuck_after_s", "stuck_radius_m"});
  o.enabled = node.get_bool("enabled", o.enabled);
  // Ranges as in validate(); its open lower ends are enforced by validate_at below.
  o.time_to_contact_s = node.get_double("time_to_contact_s", o.time_to_contact_s, {0.0, 10.0});
  o.prediction_step_s = node.get_double("prediction_step_s", o.prediction_step_s, {0.0, 1.0});
  o.min_clearance_m = node.get_double("min_clearance_m", o.min_clearance_m, {0.0, 5.0});
  o.back_off_m = node.get_double("back_off_m", o.back_off_m, {0.0, 20.0});
  o.min_height_agl_m = node.get_double("min_height_agl_m", o.min_height_agl_m, {0.0, 50.0});
  o.settle_position_m = node.get_double("settle_position_m", o.settle_position_m, {0.0, 5.0});
  o.settle_speed_mps = node.get_double("settle_speed_mps", o.settle_speed_mps, {0.0, 5.0});
  o.max_takeover_s = node.get_double("max_takeover_s", o.max_takeover_s, {0.0, 600.0});
  o.cooldown_s = node.get_double("cooldown_s", o.cooldown_s, {0.0, 60.0});
  o.stuck_after_s = node.get_double("stuck_after_s", o.stuck_after_s, {0.0, 3600.0});
  o.stuck_radius_m = node.get_double("stuck_radius_m", o.stuck_radius_m, {0.0, 100.0});
  o.position_gain_per_s2 = node.get_double("position_gain_per_s2", o.position_gain_per_s2, {0.0, 50.0});
  o.velocity_gain_per_s = node.get_double("velocity_gain_per_s", o.velocity_gain_per_s, {0.0, 50.0});
  o.max_tilt_rad = node.get_double("max_tilt_rad", o.max_tilt_rad, {0.0, 1.4});
  o.climb_gain_per_s = node.get_double("climb_gain_per_s", o.climb_gain_per_s, {0.0, 20.0});
  o.max_climb_rate_mps = node.get_double("max_climb_rate_mps", o.max_climb_rate_mps, {0.0, 10.0});
  detail::validate_at(node, o);
  return o;
}

std::string to_string(InterventionReason reason) {
  switch (reason) {
    case InterventionReason::kTimeToContact: return "time to contact";
    case InterventionReason::kClearance: return "clearance";
    case InterventionReason::kContact: return "contact";
    case InterventionReason::kStuck: return "stuck";
  }
  return "unknown reason";
}

ContactPrediction predict_contact(const world::Forest& forest, const Eigen::Vector3d& p_world_m,
                                  const Eigen::Vector3d& v_world_mps, double radius_m, double horizon_s,
                                  double step_s) {
  ContactPrediction out;
  const world::ObstacleDistance now = forest.nearest_obstacle(p_world_m, radius_m);
  if (now.distance_m <= 0.0) return {true, 0.0, now.obstacle_id};
  const double speed = v_world_mps.norm();
  if (!(speed > 1e-9) || !(horizon_s > 0.0) || !(step_s > 0.0)) return out;
  // Samples no further apart than half the radius: a sphere stepping that far cannot pass a
  // surface without a sample touching it, except for grazes shallower than ~3% of the radius.
  const double dt = std::min(step_s, 0.5 * radius_m / speed);
  double t_prev = 0.0;
  double d_prev = now.distance_m;
  for (int k = 1;; ++k) {
    const double t = std::min(k * dt, horizon_s);
    const world::ObstacleDistance d = forest.nearest_obstacle(p_world_m + t * v_world_mps, radius_m);
    if (d.distance_m <= 0.0) {
      // The gap shrinks about linearly between samples (exactly so for a flat surface).
      out.hit = true;
      out.time_s = t_prev + (t - t_prev) * d_prev / (d_prev - d.distance_m);
      out.obstacle_id = d.obstacle_id;
      return out;
    }
    if (t >= horizon_s) return out;
    t_prev = t;
    d_prev = d.distance_m;
  }
}

SafetyPilot::SafetyPilot(const SafetyPilotOptions& options, double vehicle_radius_m)
    : options_(options), vehicle_radius_m_(vehicle_radius_m) {
  options_.validate();
  config::check_in_range(kOptionsName, "vehicle_radius_m", vehicle_radius_m, {0.0, 10.0});
}

std::optional<AttitudeSetpoint> SafetyPilot::update(const TruthSample& truth, const world::Forest& forest) {
  // The segment since the last update was flown by whoever was in control during it.
  const Eigen::Vector2d xy = truth.p_world_m.head<2>();
  if (last_xy_m_ && !in_control_) autonomous_distance_m_ += (xy - *last_xy_m_).norm();
  last_xy_m_ = xy;
  if (!options_.enabled) return std::nullopt;
  if (!anchor_xy_m_ || (xy - *anchor_xy_m_).norm() >= options_.stuck_radius_m) {
    previous_anchor_xy_m_ = anchor_xy_m_;
    anchor_xy_m_ = xy;
    anchor_t_ns_ = truth.t_ns;
  }

  if (in_control_) {
    const bool settled = (truth.p_world_m - target_world_m_).norm() <= options_.settle_position_m &&
                         truth.v_world_mps.norm() <= options_.settle_speed_mps;
    const bool timed_out = seconds(truth.t_ns - takeover_t_ns_) >= options_.max_takeover_s;
    if (settled || timed_out) {
      if (!settled) ++timed_out_handbacks_;
      in_control_ = false;
      handback_t_ns_ = truth.t_ns;
      anchor_t_ns_ = truth.t_ns;  // the flight software gets stuck_after_s again from here
      setpoint_ = AttitudeSetpoint::level_hover();
      return std::nullopt;
    }
    setpoint_ = control(truth);
    return setpoint_;
  }

  if (const auto why = trigger(truth, forest)) {
    take_over(truth, forest, why->first, why->second);
    setpoint_ = control(truth);
    return setpoint_;
  }
  return std::nullopt;
}

std::optional<std::pair<InterventionReason, std::uint32_t>> SafetyPilot::trigger(const TruthSample& truth,
                                                                                 const world::Forest& forest) const {
  const world::ObstacleDistance nearest = forest.nearest_obstacle(truth.p_world_m, vehicle_radius_m_);
  if (truth.in_contact || nearest.distance_m <= 0.0) {
    return std::pair{InterventionReason::kContact, nearest.obstacle_id};
  }
  if (handback_t_ns_ && seconds(truth.t_ns - *handback_t_ns_) < options_.cooldown_s) return std::nullopt;

  const ContactPrediction predicted =
      predict_contact(forest, truth.p_world_m, truth.v_world_mps, vehicle_radius_m_, options_.time_to_contact_s,
                      options_.prediction_step_s);
  if (predicted.hit) return std::pair{InterventionReason::kTimeToContact, predicted.obstacle_id};

  if (nearest.distance_m < options_.min_clearance_m) {
    const Eigen::Vector3d towards = nearest.closest_point_world_m - truth.p_world_m;
    if (truth.v_world_mps.dot(towards) > 0.0) return std::pair{InterventionReason::kClearance, nearest.obstacle_id};
  }
  if (options_.stuck_after_s > 0.0 && seconds(truth.t_ns - anchor_t_ns_) >= options_.stuck_after_s)
    return std::pair{InterventionReason::kStuck, nearest.obstacle_id};
  return std::nullopt;
}

void SafetyPilot::take_over(const TruthSample& truth, const world::Forest& forest, InterventionReason reason,
                            std::uint32_t obstacle_id) {
  InterventionEvent e;
  e.t_ns = truth.t_ns;
  e.pos_w_m = truth.p_world_m;
  e.speed_mps = truth.v_world_mps.norm();
  e.reason = reason;
  e.obstacle_id = obstacle_id;
  e.autonomous_distance_m = autonomous_distance_m_ - distance_at_last_event_m_;
  events_.push_back(e);
  distance_at_last_event_m_ = autonomous_distance_m_;

  // Back along the way the vehicle came (known free), or straight away from the surface when
  // it was not moving horizontally (drifted against a trunk, sitting on the ground). Stuck:
  // toward where it was before it stopped.
  Eigen::Vector2d back = -truth.v_world_mps.head<2>();
  if (reason == InterventionReason::kStuck && previous_anchor_xy_m_) back = *previous_anchor_xy_m_ - truth.p_world_m.head<2>();
  if (back.norm() < kMinApproachSpeedMps) {
    const world::ObstacleDistance nearest = forest.nearest_obstacle(truth.p_world_m, vehicle_radius_m_);
    back = (truth.p_world_m - nearest.closest_point_world_m).head<2>();
  }
  const double n = back.norm();
  const Eigen::Vector2d target_xy = n > 1e-9 ? Eigen::Vector2d(truth.p_world_m.head<2>() + options_.back_off_m * back / n)
                                             : Eigen::Vector2d(truth.p_world_m.head<2>());
  const double floor_z = forest.ground_height_m(target_xy.x(), target_xy.y()) + options_.min_height_agl_m;
  target_world_m_ = {target_xy.x(), target_xy.y(), std::max(truth.p_world_m.z(), floor_z)};
  hold_yaw_rad_ = yaw_of(truth.q_world_body);
  takeover_t_ns_ = truth.t_ns;
  in_control_ = true;
  anchor_xy_m_.reset();  // the back-off is no progress of the flight software's
  previous_anchor_xy_m_.reset();
}

AttitudeSetpoint SafetyPilot::control(const TruthSample& truth) const {
  const SafetyPilotOptions& o = options_;
  const Eigen::Vector3d e = target_world_m_ - truth.p_world_m;
  Eigen::Vector2d a_xy = o.position_gain_per_s2 * e.head<2>() - o.velocity_gain_per_s * truth.v_world_mps.head<2>();
  const double a_max = kGravityMps2 * std::tan(o.max_tilt_rad);
  if (a_xy.norm() > a_max) a_xy *= a_max / a_xy.norm();

  // World-frame acceleration into body-frame tilts (attitude_setpoint.hpp): with the height
  // held, forward = g tan(pitch) and left = -g tan(roll) / cos(pitch).
  const double yaw = yaw_of(truth.q_world_body);
  const double c = std::cos(yaw), s = std::sin(yaw);
  const double a_forward = c * a_xy.x() + s * a_xy.y();
  const double a_left = -s * a_xy.x() + c * a_xy.y();
  const double pitch = std::atan2(a_forward, kGravityMps2);
  const double roll = std::atan2(-a_left * std::cos(pitch), kGravityMps2);
  const TiltSetpoint tilt = saturate_tilt(roll, pitch, o.max_tilt_rad);

  AttitudeSetpoint sp;
  sp.roll_rad = tilt.roll_rad;
  sp.pitch_rad = tilt.pitch_rad;
  sp.yaw_mode = YawMode::kAngle;
  sp.yaw_rad = hold_yaw_rad_;
  sp.vertical_mode = VerticalMode::kClimbRate;
  sp.climb_rate_mps = std::clamp(o.climb_gain_per_s * e.z(), -o.max_climb_rate_mps, o.max_climb_rate_mps);
  return sp;
}

}  // namespace mav::sim
