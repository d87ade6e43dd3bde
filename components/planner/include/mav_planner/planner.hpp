#pragma once
// Choosing the trajectory to fly (seed Sec. IV-C and V-A): every library trajectory is placed at
// the vehicle (its heading frame rotated into the world by the request's heading, at the
// current height) and checked against each depth hypothesis' map. "The trajectory which is least
// likely to collide on average in all interpretations is then chosen" (Sec. IV-C):
//
//   collides_h(j)  = some sample of j with 0 < s <= collision_horizon_m has clearance below
//                    vehicle_radius_m in hypothesis h's map;
//   P_collision(j) = mean over the hypotheses in use of collides_h(j)
//                    (kMulti: mean, near, far; kSingle: the mean map only);
//   cost(j)        = w_proximity * mean_h mean_samples clamp((r + margin - clearance) / margin, 0, 1)
//                  + w_goal * |end_xy - goal_xy|                           (m)
//                  + w_heading * |wrap(end yaw - bearing end -> goal)|     (rad)
//                  + w_smoothness * d(j, previous choice)                   (library metric, m).
// The choice is the lowest P_collision, then the lowest cost, then the lowest index
// (weight_collision = 0, the paper's rule taken literally); with weight_collision > 0 it is the
// lowest weight_collision * P_collision + cost among those at most max_collision_probability
// (see the option for why). If the lowest P_collision exceeds max_collision_probability there is
// no safe trajectory: safe = false,
// library_index = -1 and no points, and the vehicle stops (the controller brakes and holds when
// no new trajectory comes).
//
// The start sample (s = 0) is left out of the collision test: it is where the vehicle already
// is, the same for every candidate, so it cannot tell them apart, and counting it would pin a
// vehicle that has stopped next to a (possibly spurious) voxel there for good.
//
// The check is at the samples (0.25 m apart by default), not along the continuous arc: a voxel
// beside the path is missed only where its lateral offset lies in
// (sqrt(r^2 - (spacing/2)^2), r) = (0.327, 0.35) m for the defaults, and the proximity term
// still sees it; the grid's interpolation error (CollisionGrid::max_error_m) adds to this.
//
// The goal is used in the horizontal plane only (the library is planar).
#include <array>
#include <string>
#include <limits>
#include <vector>

#include <Eigen/Core>

#include "mav_config/config.hpp"
#include "mav_planner/collision_grid.hpp"
#include "mav_planner/library.hpp"

namespace mav::planner {

inline constexpr int kMaxHypotheses = 3;
/// Hypothesis order of the maps (Sec. IV-C): the mean depth and the +-1 sigma inverse depths.
enum HypothesisIndex : int { kMeanHypothesis = 0, kNearHypothesis = 1, kFarHypothesis = 2 };
const char* hypothesis_name(int h);

enum class HypothesisUse {
  kMulti,   ///< score on every map given (mean, near, far): the seed's hedge
  kSingle,  ///< score on the mean map only (the seed's "single best prediction" baseline)
};
std::string to_string(HypothesisUse use);

struct PlannerOptions {
  /// A sample closer than this to an occupied voxel centre collides, m.
  double vehicle_radius_m = 0.35;
  /// Clearance band beyond the radius that still costs (proximity term), m.
  double safety_margin_m = 0.30;
  /// Samples up to this arc length are collision-checked, m (default: the whole 5 m).
  double collision_horizon_m = 5.0;
  /// Cost weights (see the header comment for the terms and their units).
  double weight_proximity = 2.0;
  double weight_goal_per_m = 1.0;
  double weight_heading_per_rad = 0.5;
  double weight_smoothness_per_m = 0.3;
  /// Largest P_collision still flown. 0.5: fly what at most one of three hypotheses (or, with
  /// kSingle, none) says collides, i.e. stop only when a majority of the interpretations sees
  /// every trajectory blocked. The pessimistic near map alone can then not stop the vehicle,
  /// which would otherwise halt at every noisy depth map, while its vote still steers the
  /// choice towards trajectories clear in all three whenever one exists.
  double max_collision_probability = 0.5;
  HypothesisUse hypotheses = HypothesisUse::kMulti;
  /// Speed the chosen trajectory is timed for, m/s; at most the library's design speed.
  double speed_mps = 1.5;
  /// Half the camera's horizontal field of view, rad; 0: off. A map holds only what the camera
  /// has seen, so a trajectory into space outside the view is not known to be free, only
  /// unobserved: its samples there (beyond seen_radius_m, where the vehicle itself has just
  /// been) count as colliding in every hypothesis. Without it the least-collision rule prefers
  /// the sharpest turns into unseen space over a goal-ward trajectory one noisy hypothesis
  /// grazes, and the vehicle wanders (flights in the high-density forest turned back and looped).
  double field_of_view_half_rad = 0.0;
  double seen_radius_m = 1.0;
  /// 0: choose by P_collision first and by cost only among equals. With three hypotheses P
  /// takes four values, so that rule throws away every trajectory the pessimistic near map
  /// alone grazes, whatever it gains: in the high-density forest the vehicle took any direction
  /// all three maps call free over the goal-ward one, and wandered (a 120 m flight made 7 m of
  /// progress toward the goal; the single-map planner made 117 m). > 0: P_collision costs this
  /// much per unit, so a near-map-only graze (P = 1/3) is avoided when that costs less than
  /// weight_collision / 3 of the other terms (metres of goal distance at w_goal = 1).
  double weight_collision = 0.0;
  /// The local grids the maps are turned into (key `grid:`).
  CollisionGridOptions grid;

  /// Throws config::ConfigError naming the key and its allowed range.
  void validate() const;
  /// Keys as the fields, `hypotheses: multi|single`, `grid:` a CollisionGridOptions map.
  static PlannerOptions from_config(const config::Node& node);
};

struct PlanRequest {
  /// Vehicle position, world frame; the trajectory starts here at this height, m.
  Eigen::Vector3d pos_w_m = Eigen::Vector3d::Zero();
  /// Direction of the library's x axis in the world (the node passes the velocity heading when
  /// moving, else the yaw), rad.
  double heading_rad = 0.0;
  Eigen::Vector3d goal_w_m = Eigen::Vector3d::Zero();
  /// Library index chosen last time (smoothness term), -1 for none.
  int previous_index = -1;
  /// Where the camera looks (the vehicle's yaw), rad; NaN: heading_rad. For the field of view.
  double view_yaw_rad = std::numeric_limits<double>::quiet_NaN();
};

/// One point of the chosen trajectory, world frame (the fields of mav::msg::TrajectoryPoint).
struct PlannedPoint {
  double t_from_start_s = 0.0;
  Eigen::Vector3d pos_w_m = Eigen::Vector3d::Zero();   ///< z = the request's height
  Eigen::Vector3d vel_w_mps = Eigen::Vector3d::Zero(); ///< tangent * speed_mps
  double yaw_rad = 0.0;                                ///< tangent heading, wrapped to (-pi, pi]
};

struct CostTerms {
  double proximity = 0.0;   ///< weighted
  double goal = 0.0;        ///< weighted
  double heading = 0.0;     ///< weighted
  double smoothness = 0.0;  ///< weighted
  double total() const { return proximity + goal + heading + smoothness; }
};

struct PlanResult {
  bool safe = false;
  int library_index = -1;  ///< into TrajectoryLibrary::trajectories; -1 when not safe
  int mother_index = -1;
  int hypotheses_used = 0;
  // Per library trajectory:
  std::vector<double> collision_probability;
  std::vector<std::array<bool, kMaxHypotheses>> collides;          ///< false for unused hypotheses
  std::vector<std::array<float, kMaxHypotheses>> min_clearance_m;  ///< over the checked samples; 0 when unused
  std::vector<CostTerms> costs;
  /// The chosen trajectory at speed_mps, world frame; empty when not safe.
  std::vector<PlannedPoint> trajectory;
  double grid_build_ms = 0.0;  ///< plan_from_points only
  double scoring_ms = 0.0;
};

/// Scores the library against `grids` (hypothesis order mean, near, far; 1 to 3 of them; kSingle
/// uses grids[0] only). Throws std::invalid_argument for an empty library, no or too many grids,
/// a grid that does not cover the library at the request (centre, half extent, height), a grid
/// whose cap is below radius + margin, a non-finite request, previous_index outside
/// [-1, size), or a speed above the library's design speed; config::ConfigError for bad options.
PlanResult plan(const TrajectoryLibrary& library, const PlanRequest& request, const std::vector<CollisionGrid>& grids,
                const PlannerOptions& options);

/// Builds the grids (only those the hypothesis use needs) from occupied voxel centres around the
/// request, timing it in grid_build_ms, then plan().
PlanResult plan_from_points(const TrajectoryLibrary& library, const PlanRequest& request,
                            const std::vector<std::vector<Eigen::Vector3f>>& occupied_w_m, double resolution_m,
                            const PlannerOptions& options);

}  // namespace mav::planner
