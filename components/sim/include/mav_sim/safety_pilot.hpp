#pragma once
// The simulated safety pilot: the person with the radio who, in the paper's flight tests,
// overrides the flight software "at the point at which the pilot needs to overwrite the commands
// ... so as to prevent the drone from an inevitable crash" (seed Sec. VI-C). Autonomy is then
// measured as the average distance flown autonomously between such interventions (Fig. 9).
//
// The pilot belongs to the simulator, never to the flight software: it watches the TRUE state
// and the true forest, which no onboard component can see.
//
//   watching --trigger--> in control (backs off) --settled or timed out--> watching (cooldown)
//
// Triggers, checked on each update while watching:
//   - contact: the vehicle's sphere touches a trunk or the ground (always, even in cooldown);
//   - time to contact: the sphere, moved along the straight line of the current velocity,
//     would touch a trunk or the ground within time_to_contact_s (predict_contact());
//   - clearance: the gap between the sphere and the nearest surface is below min_clearance_m
//     while the vehicle moves towards it;
//   - stuck (stuck_after_s > 0): the vehicle has not moved stuck_radius_m horizontally for
//     stuck_after_s — hovering in front of an obstacle, real or not, that the flight software
//     will not pass. A pilot would not wait forever either: it backs off along the way it came
//     (toward where it was before it stopped), which also gives the camera the parallax that
//     a hovering monocular VO cannot get by itself, and hands back.
// The last two wait cooldown_s after a hand-back, so that one incident is not counted twice
// while the flight software takes the vehicle back from rest.
//
// In control, the pilot flies the vehicle back_off_m opposite its approach direction (the
// horizontal velocity at the takeover) at the takeover height: the path just flown is known to
// be free, which is not true of "directly away from the obstacle" in a cluttered forest. The law
// is a PD on the true position and velocity, turned into the same AttitudeSetpoint the flight
// software's commands become (tilt for the horizontal acceleration, climb rate for height,
// heading held in angle mode). It hands back once within settle_position_m of the back-off point
// and slower than settle_speed_mps, or after max_takeover_s.
//
// Pure logic: deterministic, no clock of its own (time is the truth's t_ns).
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "mav_config/config.hpp"
#include "mav_sim/attitude_setpoint.hpp"
#include "mav_world/forest.hpp"

namespace mav::sim {

struct TruthSample;  // simulation.hpp

struct SafetyPilotOptions {
  /// Off by default, so existing configurations fly exactly as before.
  bool enabled = false;
  /// Take over when the predicted time to contact along the current velocity drops below
  /// this, s. 0.5 s at the paper's 1.5 m/s is 0.75 m: enough to stop (about 0.45 m at
  /// max_tilt_rad with the attitude response; 0.41 m measured from 1.48 m/s in simulation).
  double time_to_contact_s = 0.5;
  /// Spacing in time of the samples of the predicted straight line, s (the spacing in metres
  /// is further capped at half the vehicle radius so a fast vehicle cannot step over a trunk).
  double prediction_step_s = 0.05;
  /// Also take over when the sphere's gap to the nearest surface is below this while the
  /// vehicle closes on it, m.
  double min_clearance_m = 0.05;
  /// Distance flown back, opposite the approach direction, m.
  double back_off_m = 1.0;
  /// The back-off point is never lower than this above the ground below it, m.
  double min_height_agl_m = 1.0;
  /// Hand back within this distance of the back-off point (3-D), m...
  double settle_position_m = 0.1;
  /// ...and below this speed, m/s.
  double settle_speed_mps = 0.15;
  /// Hand back after this long in control even if not settled (a gust holding it off), s.
  double max_takeover_s = 10.0;
  /// After a hand-back, the time-to-contact and clearance triggers wait this long, s.
  double cooldown_s = 0.5;
  /// Take over when the vehicle has stayed within stuck_radius_m (horizontal) for this long, s;
  /// 0: never (the default; missions turn it on). The clock restarts at every hand-back.
  double stuck_after_s = 0.0;
  double stuck_radius_m = 1.0;
  /// PD law a_xy = kp (p_target - p) - kd v, horizontal, world frame: kp in 1/s^2...
  double position_gain_per_s2 = 2.0;
  /// ...and kd in 1/s (with kp = 2: natural frequency 1.4 rad/s, damping 0.9, plus the drag).
  double velocity_gain_per_s = 2.5;
  /// Largest tilt the pilot commands, rad (30 deg; the airframe flies at most 35 deg).
  double max_tilt_rad = 0.5235987755982988;
  /// Height: climb rate = climb_gain_per_s (z_target - z), clipped to max_climb_rate_mps.
  double climb_gain_per_s = 1.5;
  double max_climb_rate_mps = 1.0;

  /// Throws config::ConfigError ("sim::SafetyPilotOptions: key ...") for a setting that cannot work.
  void validate() const;
  /// Reads the keys named like the fields; refuses unknown keys. A null node gives the defaults.
  static SafetyPilotOptions from_config(const config::Node& node);
};

/// What made the pilot take over.
enum class InterventionReason : std::uint8_t {
  kTimeToContact,  ///< predicted contact within time_to_contact_s
  kClearance,      ///< closing on a surface nearer than min_clearance_m
  kContact,        ///< already touching
  kStuck,          ///< no progress for stuck_after_s
};
std::string to_string(InterventionReason reason);

/// One takeover (seed Sec. VI-C: "an intervention").
struct InterventionEvent {
  std::int64_t t_ns = 0;
  Eigen::Vector3d pos_w_m = Eigen::Vector3d::Zero();
  double speed_mps = 0.0;
  InterventionReason reason = InterventionReason::kTimeToContact;
  /// Tree id or world::kGroundId: the obstacle the prediction hit (or the nearest one).
  std::uint32_t obstacle_id = world::kGroundId;
  /// Horizontal path length flown autonomously since the previous intervention (or the start).
  double autonomous_distance_m = 0.0;
};

/// The sphere moved along a straight line at constant velocity.
struct ContactPrediction {
  bool hit = false;
  /// Time of the first touch (interpolated between samples), s; 0 when already touching.
  double time_s = 0.0;
  std::uint32_t obstacle_id = world::kGroundId;
};

/// First touch of the sphere (radius_m at p_world_m moving at v_world_mps) with a trunk or the
/// ground within horizon_s, found by sampling the line every min(step_s, radius_m / 2 / speed)
/// with Forest::nearest_obstacle() (the query Simulation::resolve_contact uses) and
/// interpolating the gap linearly between the last free and the first touching sample.
ContactPrediction predict_contact(const world::Forest& forest, const Eigen::Vector3d& p_world_m,
                                  const Eigen::Vector3d& v_world_mps, double radius_m, double horizon_s,
                                  double step_s);

class SafetyPilot {
 public:
  /// Throws config::ConfigError for invalid options or a vehicle radius outside [0, 10] m.
  SafetyPilot(const SafetyPilotOptions& options, double vehicle_radius_m);

  /// Watches the truth at truth.t_ns (non-decreasing between calls): accumulates the
  /// autonomous distance, decides a takeover or hand-back, and returns the set-point to fly
  /// until the next update while in control (nullopt: the flight software flies). When
  /// disabled it only measures the distance and never takes over.
  std::optional<AttitudeSetpoint> update(const TruthSample& truth, const world::Forest& forest);

  bool in_control() const { return in_control_; }
  /// The set-point of the last update while in control (level hover otherwise).
  const AttitudeSetpoint& setpoint() const { return setpoint_; }
  std::uint64_t interventions() const { return events_.size(); }
  /// Every intervention so far, oldest first.
  const std::vector<InterventionEvent>& events() const { return events_; }
  /// Horizontal path length of the truth while the pilot was not in control, m.
  double autonomous_distance_m() const { return autonomous_distance_m_; }
  /// Where the pilot flies to while in control (valid once it has taken over).
  const Eigen::Vector3d& target_world_m() const { return target_world_m_; }
  /// Number of hand-backs that came from max_takeover_s rather than settling.
  std::uint64_t timed_out_handbacks() const { return timed_out_handbacks_; }
  const SafetyPilotOptions& options() const { return options_; }

 private:
  /// The reason to take over now, if any, with the obstacle concerned.
  std::optional<std::pair<InterventionReason, std::uint32_t>> trigger(const TruthSample& truth,
                                                                      const world::Forest& forest) const;
  void take_over(const TruthSample& truth, const world::Forest& forest, InterventionReason reason,
                 std::uint32_t obstacle_id);
  AttitudeSetpoint control(const TruthSample& truth) const;

  SafetyPilotOptions options_;
  double vehicle_radius_m_;
  bool in_control_ = false;
  AttitudeSetpoint setpoint_;
  std::vector<InterventionEvent> events_;
  double autonomous_distance_m_ = 0.0;
  double distance_at_last_event_m_ = 0.0;
  std::optional<Eigen::Vector2d> last_xy_m_;
  // Stuck detection: where the vehicle was when it last moved stuck_radius_m, and when; and the
  // anchor before it (where it came from: the back-off direction of a stuck takeover).
  std::optional<Eigen::Vector2d> anchor_xy_m_, previous_anchor_xy_m_;
  std::int64_t anchor_t_ns_ = 0;
  std::int64_t takeover_t_ns_ = 0;
  std::optional<std::int64_t> handback_t_ns_;
  Eigen::Vector3d target_world_m_ = Eigen::Vector3d::Zero();
  double hold_yaw_rad_ = 0.0;
  std::uint64_t timed_out_handbacks_ = 0;
};

}  // namespace mav::sim
