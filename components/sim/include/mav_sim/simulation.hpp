#pragma once
// The simulated world in motion: the quad-rotor flying the autopilot's set-point through the
// wind, among the trees of a forest, with contacts detected and resolved. Advances in fixed
// physics steps (integer nanoseconds, so two runs of the same options are bitwise identical)
// and reports the truth once per truth period. DDS-free: the sim node publishes what it returns.
// A safety pilot (safety_pilot.hpp, seed Sec. VI-C) may override the autopilot's set-point to
// prevent a crash; it is off unless SimulationOptions::safety_pilot.enabled.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "mav_config/config.hpp"
#include "mav_sim/autopilot_guard.hpp"
#include "mav_sim/quadrotor.hpp"
#include "mav_sim/safety_pilot.hpp"
#include "mav_sim/wind.hpp"
#include "mav_world/forest.hpp"

namespace mav::sim {

struct SimulationOptions {
  double physics_rate_hz = 1000.0;   // rigid-body integration rate
  double truth_rate_hz = 200.0;      // ground truth / clock rate; divides physics_rate_hz
  double vehicle_radius_m = 0.25;    // collision sphere around the body origin
  double start_height_agl_m = 1.5;   // start hovering this high above the ground at the forest's start point
  double start_yaw_rad = 0.0;
  QuadrotorParams quadrotor;         // key `quadrotor:`
  WindOptions wind;                  // key `wind:`
  GuardOptions guard;                // key `guard:`
  SafetyPilotOptions safety_pilot;   // key `safety_pilot:` (disabled by default)

  std::int64_t physics_step_ns() const;
  int physics_steps_per_truth() const;
  void validate() const;
  /// Reads the keys above from `node` (the world is configured separately).
  static SimulationOptions from_config(const config::Node& node);
};

/// The truth at one instant, in the units and frames of the GroundTruth message.
struct TruthSample {
  std::int64_t t_ns = 0;
  Eigen::Vector3d p_world_m = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_world_body = Eigen::Quaterniond::Identity();
  Eigen::Vector3d v_world_mps = Eigen::Vector3d::Zero();
  Eigen::Vector3d omega_body_radps = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_world_mps2 = Eigen::Vector3d::Zero();
  Eigen::Vector3d wind_world_mps = Eigen::Vector3d::Zero();
  bool in_contact = false;
  /// The safety pilot flies the vehicle (the flight software's commands are not flown).
  bool pilot_in_control = false;
};

/// The vehicle's sphere touched a tree or the ground (reported once per contact, at its start).
struct ContactEvent {
  std::int64_t t_ns = 0;
  Eigen::Vector3d p_world_m = Eigen::Vector3d::Zero();
  double speed_mps = 0.0;
  std::uint32_t obstacle_id = world::kGroundId;
};

class Simulation {
 public:
  Simulation(const SimulationOptions& options, world::Forest forest);

  /// Runs one truth period of physics steps and returns the truth at its end.
  TruthSample advance();
  /// The truth now, without advancing.
  TruthSample truth() const;

  /// Hands a command to the simulated autopilot; the reason when it is rejected.
  std::optional<RejectReason> submit_command(const AttitudeSetpoint& command);
  /// Contacts that began since the last call.
  std::vector<ContactEvent> take_contacts();
  /// The safety pilot's takeovers since the last call.
  std::vector<InterventionEvent> take_interventions();

  std::int64_t time_ns() const { return t_ns_; }
  const AutopilotGuard& guard() const { return guard_; }
  const world::Forest& forest() const { return forest_; }
  const SimulationOptions& options() const { return options_; }
  std::uint64_t contact_count() const { return contacts_total_; }
  const SafetyPilot& safety_pilot() const { return pilot_; }

 private:
  void physics_step();
  /// Pushes the sphere out of what it penetrates and removes the velocity into it (a dead stop
  /// against the surface, no bounce), recording the contact when it begins.
  void resolve_contact();

  SimulationOptions options_;
  world::Forest forest_;
  Quadrotor quadrotor_;
  WindModel wind_;
  AutopilotGuard guard_;
  SafetyPilot pilot_;
  std::int64_t t_ns_ = 0;
  Eigen::Vector3d wind_now_ = Eigen::Vector3d::Zero();
  bool in_contact_ = false;
  std::vector<ContactEvent> new_contacts_;
  std::uint64_t contacts_total_ = 0;
  std::size_t interventions_taken_ = 0;  ///< pilot_.events() already handed out
};

}  // namespace mav::sim
