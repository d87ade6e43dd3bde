#include "mav_sim/simulation.hpp"

#include <cmath>
#include <stdexcept>

namespace mav::sim {

namespace {

double seconds(std::int64_t t_ns) { return 1e-9 * static_cast<double>(t_ns); }

}  // namespace

std::int64_t SimulationOptions::physics_step_ns() const {
  return static_cast<std::int64_t>(std::llround(1e9 / physics_rate_hz));
}

int SimulationOptions::physics_steps_per_truth() const {
  return static_cast<int>(std::llround(physics_rate_hz / truth_rate_hz));
}

void SimulationOptions::validate() const {
  if (!(physics_rate_hz >= 200.0 && physics_rate_hz <= 20000.0)) {
    throw std::invalid_argument("physics_rate_hz must be in [200, 20000]");
  }
  const double ratio = physics_rate_hz / truth_rate_hz;
  if (!(truth_rate_hz > 0) || ratio < 1.0 || std::fabs(ratio - std::round(ratio)) > 1e-9) {
    throw std::invalid_argument("truth_rate_hz must divide physics_rate_hz");
  }
  if (std::fmod(1e9, physics_rate_hz) != 0.0) {
    throw std::invalid_argument("physics_rate_hz must give a whole number of nanoseconds per step");
  }
}

SimulationOptions SimulationOptions::from_config(const config::Node& node) {
  SimulationOptions o;
  if (node.is_null()) return o;
  node.reject_unknown_keys({"physics_rate_hz", "truth_rate_hz", "vehicle_radius_m", "start_height_agl_m",
                            "start_yaw_rad", "quadrotor", "wind", "guard", "safety_pilot"});
  o.physics_rate_hz = node.get_double("physics_rate_hz", o.physics_rate_hz, {200.0, 20000.0});
  o.truth_rate_hz = node.get_double("truth_rate_hz", o.truth_rate_hz, {50.0, 20000.0});
  o.vehicle_radius_m = node.get_double("vehicle_radius_m", o.vehicle_radius_m, {0.05, 2.0});
  o.start_height_agl_m = node.get_double("start_height_agl_m", o.start_height_agl_m, {0.3, 50.0});
  o.start_yaw_rad = node.get_double("start_yaw_rad", o.start_yaw_rad, {-M_PI, M_PI});
  if (node.has("quadrotor")) o.quadrotor = QuadrotorParams::from_config(node.child("quadrotor"));
  if (node.has("wind")) o.wind = WindOptions::from_config(node.child("wind"));
  if (node.has("guard")) o.guard = GuardOptions::from_config(node.child("guard"));
  if (node.has("safety_pilot")) o.safety_pilot = SafetyPilotOptions::from_config(node.child("safety_pilot"));
  const double ratio = o.physics_rate_hz / o.truth_rate_hz;
  if (ratio < 1.0 || std::fabs(ratio - std::round(ratio)) > 1e-9) {
    node.fail("truth_rate_hz", "a divisor of physics_rate_hz (" + std::to_string(o.physics_rate_hz) + ")",
              std::to_string(o.truth_rate_hz));
  }
  if (std::fmod(1e9, o.physics_rate_hz) != 0.0) {
    node.fail("physics_rate_hz", "a rate with a whole number of nanoseconds per step (e.g. 1000, 2000, 4000)");
  }
  return o;
}

Simulation::Simulation(const SimulationOptions& options, world::Forest forest)
    : options_(options),
      forest_(std::move(forest)),
      wind_(options.wind),
      guard_(options.guard),
      pilot_(options.safety_pilot, options.vehicle_radius_m) {
  options_.validate();
  const auto& fo = forest_.options();
  const Eigen::Vector3d start(fo.start_x_m, fo.start_y_m,
                              forest_.ground_height_m(fo.start_x_m, fo.start_y_m) + options_.start_height_agl_m);
  quadrotor_ = Quadrotor(options_.quadrotor, Quadrotor::hover_state(options_.quadrotor, start, options_.start_yaw_rad));
  wind_now_ = wind_.wind_world_mps(0.0);
  pilot_.update(truth(), forest_);  // the pilot's first look: where the autonomous distance starts
}

std::optional<RejectReason> Simulation::submit_command(const AttitudeSetpoint& command) {
  return guard_.submit(command, seconds(t_ns_));
}

void Simulation::physics_step() {
  const std::int64_t dt_ns = options_.physics_step_ns();
  // The guard still takes the flight software's commands while the pilot flies; they are not flown.
  const AttitudeSetpoint setpoint = pilot_.in_control() ? pilot_.setpoint() : guard_.active(seconds(t_ns_));
  quadrotor_.step(setpoint, wind_now_, 1e-9 * static_cast<double>(dt_ns));
  t_ns_ += dt_ns;
  wind_now_ = wind_.wind_world_mps(seconds(t_ns_));
  resolve_contact();
}

void Simulation::resolve_contact() {
  QuadrotorState s = quadrotor_.state();
  const world::ObstacleDistance d = forest_.nearest_obstacle(s.p_world_m, options_.vehicle_radius_m);
  const bool touching = d.distance_m <= 0.0;
  if (touching) {
    Eigen::Vector3d normal = s.p_world_m - d.closest_point_world_m;
    if (normal.norm() < 1e-9) normal = Eigen::Vector3d::UnitZ();
    normal.normalize();
    if (!in_contact_) {
      ContactEvent e;
      e.t_ns = t_ns_;
      e.p_world_m = s.p_world_m;
      e.speed_mps = s.v_world_mps.norm();
      e.obstacle_id = d.obstacle_id;
      new_contacts_.push_back(e);
      ++contacts_total_;
    }
    s.p_world_m -= d.distance_m * normal;  // distance is negative: move out along the normal
    const double into = s.v_world_mps.dot(normal);
    if (into < 0.0) s.v_world_mps -= into * normal;
    quadrotor_.reset(s);
  }
  in_contact_ = touching;
}

TruthSample Simulation::advance() {
  for (int i = 0; i < options_.physics_steps_per_truth(); ++i) physics_step();
  // The pilot decides once per truth period, on the truth this period ends with, and its
  // set-point is held over the next period (like a radio link's frame). Per physics step would
  // cost 5x the forest queries for nothing: 5 ms of reaction time is negligible against the
  // 0.5 s time-to-contact trigger and the back-off loop's ~1.4 rad/s bandwidth.
  pilot_.update(truth(), forest_);
  return truth();
}

TruthSample Simulation::truth() const {
  const QuadrotorState& s = quadrotor_.state();
  TruthSample t;
  t.t_ns = t_ns_;
  t.p_world_m = s.p_world_m;
  t.q_world_body = s.q_world_body;
  t.v_world_mps = s.v_world_mps;
  t.omega_body_radps = s.omega_body_radps;
  t.accel_world_mps2 = quadrotor_.accel_world_mps2();
  t.wind_world_mps = wind_now_;
  t.in_contact = in_contact_;
  t.pilot_in_control = pilot_.in_control();
  return t;
}

std::vector<InterventionEvent> Simulation::take_interventions() {
  const auto& all = pilot_.events();
  std::vector<InterventionEvent> out(all.begin() + static_cast<std::ptrdiff_t>(interventions_taken_), all.end());
  interventions_taken_ = all.size();
  return out;
}

std::vector<ContactEvent> Simulation::take_contacts() {
  std::vector<ContactEvent> out;
  out.swap(new_contacts_);
  return out;
}

}  // namespace mav::sim
