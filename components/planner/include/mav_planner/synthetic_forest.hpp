#pragma once
// Synthetic forest-like occupancy for the planner's tests and benchmark: vertical trunks as
// columns of voxels on an OctoMap-style lattice (centres at (n + 0.5) * resolution), in three
// hypotheses the way the mapper makes them (Sec. IV-C): the mean map, a "near" map whose
// trunks sit closer to the vehicle (the +1 sigma inverse depth) and a "far" map whose trunks
// sit further away, each trunk displaced along its bearing from the vehicle by a fraction of its
// range.
#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace mav::planner {

struct SyntheticForestOptions {
  int trees = 50;
  /// Trunk centres are uniform in the square |x - vehicle_x|, |y - vehicle_y| <= half_extent_m.
  double half_extent_m = 6.0;
  /// No trunk centre closer than this to the vehicle, m.
  double clear_radius_m = 1.0;
  double trunk_radius_min_m = 0.10;
  double trunk_radius_max_m = 0.30;
  /// Trunks span z in [0, height_m], m.
  double height_m = 8.0;
  double resolution_m = 0.2;
  /// Near / far displacement as a fraction of each trunk's range from the vehicle.
  double hypothesis_shift_fraction = 0.10;
  std::uint32_t seed = 1;
};

/// Three maps (mean, near, far) of occupied voxel centres, world frame. Deterministic in the
/// seed. Throws std::invalid_argument for bad options.
std::vector<std::vector<Eigen::Vector3f>> make_synthetic_forest(const SyntheticForestOptions& options,
                                                                const Eigen::Vector3d& vehicle_pos_w_m);

/// Voxel centres of one vertical trunk (lattice-aligned), appended to `out`.
void add_trunk_voxels(const Eigen::Vector2d& centre_xy_w_m, double radius_m, double z_min_m, double z_max_m,
                      double resolution_m, std::vector<Eigen::Vector3f>& out);

}  // namespace mav::planner
