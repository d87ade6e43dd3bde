#pragma once
// The planner's trajectory library (seed Sec. V-A): a mother set of constant-curvature arc
// sequences, of which a budget is picked by Green & Kelly's maximum-dispersion algorithm [18]
// ("78 trajectories of length 5 meters ... picked from a much larger library of 2401").
//
// Geometry. Every trajectory lives in the vehicle's heading frame (x forward, y left, start at
// the origin with heading 0) and is planar: the vehicle flies at its current height. It is
// `segments` pieces of equal arc length, each a circular arc (or a line) of one of `choices`
// curvatures kappa_i = i / ((choices-1)/2) * kappa_max, i = -(choices-1)/2 .. (choices-1)/2;
// the heading is continuous at every joint. Defaults: 4 segments of 1.25 m, 7 curvatures,
// 7^4 = 2401 members.
//
// Mother index m encodes the curvature steps in base `choices`, first segment most significant:
// m = sum_k (i_k + (choices-1)/2) * choices^(segments-1-k). The straight trajectory (all i_k = 0)
// is m = 1200 for the defaults.
//
// Why the library is flyable by components/controller (pure pursuit + LQR, max_tilt_rad 0.35,
// max_yaw_rate_radps 1.0, lookahead_m 1.0). kappa_max is the tighter of the two limits at the
// design speed v:
//     kappa_max = min(g tan(max_bank) / v^2, max_yaw_rate / v)
// Defaults v = 1.5 m/s, bank 15 deg, yaw rate 0.6 rad/s give min(1.17, 0.40) = 0.40 /m, i.e. a
// 2.5 m minimum turn radius. Flying the tightest arc at 1.5 m/s needs a yaw rate of 0.6 rad/s
// (the controller allows 1.0) and a lateral acceleration v^2 kappa = 0.9 m/s^2, a bank of
// atan(0.9 / 9.81) = 5.2 deg (the controller allows 20 deg): the rest of the tilt is left for
// the LQR to reject wind and tracking error. The pursuit lookahead (1 m) is well inside the
// 2.5 m radius, so the carrot stays on the arc's side and the joints' curvature steps (at most
// 2 kappa_max, with continuous heading) are smoothed by the lookahead rather than demanding a
// step in attitude. Flying faster than the design speed breaks these bounds (lateral
// acceleration grows with v^2): the planner refuses a commanded speed above it.
//
// Distance between two trajectories (the dispersion metric): the mean Euclidean distance of
// their samples at equal arc length, over all samples including the common start,
//     d(a, b) = 1/N sum_k |p_a(s_k) - p_b(s_k)|,
// a path-distance metric of the kind Green & Kelly use (they compare paths point by point along
// their length). It is a metric (symmetric, triangle inequality), in metres.
#include <string>
#include <vector>

#include "mav_config/config.hpp"

namespace mav::planner {

/// Gravity used for the bank-angle curvature limit, m/s^2.
inline constexpr double kGravityMps2 = 9.81;

struct LibraryOptions {
  /// Design speed the curvature limit is computed for, m/s (seed Sec. VI: 1.5 m/s).
  double speed_mps = 1.5;
  /// Largest bank (roll) the library may demand in a steady turn, rad (15 deg).
  double max_bank_rad = 0.26179938779914941;
  /// Largest yaw rate the library may demand, rad/s.
  double max_yaw_rate_radps = 0.6;
  /// Arc segments per trajectory.
  int segments = 4;
  /// Curvatures per segment; odd so that the straight line is one of them.
  int choices = 7;
  /// Arc length of every trajectory, m (seed Sec. V-A: 5 m).
  double length_m = 5.0;
  /// Arc-length spacing of the samples, m; must divide the segment length so that every joint is
  /// a sample (21 samples including the start for the defaults).
  double spacing_m = 0.25;
  /// Trajectories picked by maximum dispersion (seed Sec. V-A: 78).
  int budget = 78;

  /// min(g tan(max_bank) / v^2, max_yaw_rate / v), 1/m.
  double kappa_max_per_m() const;
  double segment_length_m() const { return length_m / segments; }
  /// choices^segments.
  int mother_size() const;
  /// length_m / spacing_m + 1.
  int samples_per_trajectory() const;
  /// (choices-1)/2: the largest curvature step.
  int max_step() const { return (choices - 1) / 2; }

  /// Throws config::ConfigError naming the key and its allowed range.
  void validate() const;
  /// Keys as the fields; absent keys keep the defaults.
  static LibraryOptions from_config(const config::Node& node);
};

/// One sample of a trajectory in the heading frame.
struct TrajectorySample {
  double s_m = 0.0;      ///< arc length from the start
  double x_m = 0.0;      ///< forward
  double y_m = 0.0;      ///< left
  double yaw_rad = 0.0;  ///< tangent heading, from +x towards +y (not wrapped: continuous)
};

struct LibraryTrajectory {
  int mother_index = -1;
  /// Curvature step i_k of each segment, in [-max_step, max_step].
  std::vector<int> curvature_steps;
  /// kappa_k = i_k / max_step * kappa_max, 1/m (positive: turning left).
  std::vector<double> curvatures_per_m;
  std::vector<TrajectorySample> samples;
};

/// The budgeted library the planner scores.
struct TrajectoryLibrary {
  LibraryOptions options;
  double kappa_max_per_m = 0.0;
  int mother_size = 0;
  /// The picks in the order maximum dispersion chose them (first: the straight one).
  std::vector<int> mother_indices;
  std::vector<LibraryTrajectory> trajectories;

  // Derived from the trajectories (update_derived(); build_library and load_library call it).
  /// Minimum pairwise distance of the chosen set, m (the dispersion the greedy pick reached).
  double min_pairwise_distance_m = 0.0;
  /// Largest horizontal distance of any sample from the start, m (how big a map box must be).
  double max_reach_m = 0.0;
  /// Row-major size() x size() matrix of trajectory distances, m.
  std::vector<double> distance_m;

  int size() const { return static_cast<int>(trajectories.size()); }
  double distance(int a, int b) const { return distance_m[static_cast<std::size_t>(a) * trajectories.size() + b]; }
  void update_derived();
};

/// The mother trajectory with index `mother_index` (in [0, mother_size)); samples computed in
/// closed form segment by segment (no numerical integration). Throws std::out_of_range.
LibraryTrajectory make_mother_trajectory(const LibraryOptions& options, int mother_index);
/// All choices^segments mother trajectories, index order.
std::vector<LibraryTrajectory> build_mother_set(const LibraryOptions& options);
/// Index of the straight trajectory (every step 0).
int straight_mother_index(const LibraryOptions& options);

/// The dispersion metric above; throws std::invalid_argument for different sample counts.
double trajectory_distance_m(const LibraryTrajectory& a, const LibraryTrajectory& b);
/// Minimum over pairs of `picks` (indices into `set`) of trajectory_distance_m; 0 for < 2 picks.
double min_pairwise_distance_m(const std::vector<LibraryTrajectory>& set, const std::vector<int>& picks);

/// Greedy maximum dispersion (Green & Kelly): starts from `first`, then repeatedly adds the member
/// whose minimum distance to those already picked is largest; ties (within 1e-12 m) go to the
/// lowest index, so the result is deterministic. Returns `budget` distinct indices into `set`.
std::vector<int> max_dispersion_select(const std::vector<LibraryTrajectory>& set, int first, int budget);

/// Validates the options, builds the mother set and picks `budget` of it starting from the
/// straight trajectory. Deterministic: the same options give the same library, bit for bit.
TrajectoryLibrary build_library(const LibraryOptions& options);

}  // namespace mav::planner
