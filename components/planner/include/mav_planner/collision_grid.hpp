#pragma once
// Clearance to the occupied voxels of one depth hypothesis (seed Sec. IV-C, V-A), for the
// planner's collision check.
//
// The library's trajectories are flown at the vehicle's current height, so the planner only ever
// asks for clearance at points of the horizontal plane z = height_w_m. The grid is therefore a
// horizontal slice of the 3D distance field: for every cell centre c of a 2D grid on that plane
//     D(c) = min( cap, min_v sqrt(|c_xy - v_xy|^2 + (v_z - height)^2) )
// over the occupied voxel centres v: the exact 3D distance, voxels above and below the plane
// counted with their vertical offset. It is computed as the 2D squared-distance transform of
// the sampled function f(cell) = min over the voxels in that column of (v_z - height)^2
// (Felzenszwalb & Huttenlocher's lower envelope of parabolas, one pass along x and one along y),
// started from f = cap^2 everywhere so the result is already capped. Build: O(voxels + cells).
//
// Queries are O(1): bilinear interpolation between the four surrounding cell centres. The cells
// are resolution_m / k (k the smallest integer with cell <= max_cell_m) and the grid is laid on
// the voxels' own lattice (its phase taken from the first voxel), so voxel centres coincide with
// cell centres and D is exact at cell centres. Because D is 1-Lipschitz the interpolated value
// is within max_error_m() = cell * sqrt(2) / 2 of the true distance (and much closer where D
// is smooth, e.g. at the vehicle radius away from a voxel). Voxels off that lattice are moved
// to the nearest cell centre, which may add up to another cell * sqrt(2) / 2.
//
// Distances are to voxel centres, as the planner's collision rule is stated; a voxel's own
// half-size is part of what the vehicle radius and safety margin must budget.
//
// The grid covers the square |x - centre_x|, |y - centre_y| <= half_extent_m (queries there
// are valid) plus a border of clearance_cap_m, so that voxels just outside the square still
// count. A query outside the square returns 0 (unknown space is not clear) and contains() says
// false.
#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "mav_config/config.hpp"

namespace mav::planner {

struct CollisionGridOptions {
  /// Half side of the square around the vehicle that queries may use, m. Must reach past the
  /// library's 5 m (the planner checks this).
  double half_extent_m = 6.0;
  /// Clearances are capped here, m; must be at least vehicle radius + safety margin (the planner
  /// checks this) since the cost looks no further.
  double clearance_cap_m = 1.0;
  /// Largest cell side, m; the cell is resolution_m / k for the smallest such k.
  double max_cell_m = 0.1;

  void validate() const;
  static CollisionGridOptions from_config(const config::Node& node);
};

class CollisionGrid {
 public:
  /// An empty grid (everything clear up to the cap) around the origin; for containers.
  CollisionGrid();
  /// Builds the slice at height centre_w_m.z() around centre_w_m from the occupied voxel centres
  /// (world frame) of resolution resolution_m. Non-finite points are skipped and counted.
  /// Throws std::invalid_argument for a non-finite centre or resolution outside (0, 10] m, and
  /// config::ConfigError for bad options.
  CollisionGrid(const std::vector<Eigen::Vector3f>& occupied_w_m, double resolution_m,
                const Eigen::Vector3d& centre_w_m, const CollisionGridOptions& options = {});

  /// Capped clearance at (x, y) on the slice plane, m; 0 outside the query square.
  float clearance_m(double x_w_m, double y_w_m) const;
  /// The same at the horizontal position of p (p.z() is taken to be the slice height).
  float clearance_m(const Eigen::Vector3d& p_w_m) const { return clearance_m(p_w_m.x(), p_w_m.y()); }
  /// Whether (x, y) lies in the query square.
  bool contains(double x_w_m, double y_w_m) const;

  double height_w_m() const { return height_w_m_; }
  const Eigen::Vector2d& centre_xy_w_m() const { return centre_xy_w_m_; }
  double half_extent_m() const { return options_.half_extent_m; }
  double cap_m() const { return options_.clearance_cap_m; }
  double cell_m() const { return cell_m_; }
  double resolution_m() const { return resolution_m_; }
  /// Bound on |clearance_m - true distance| for voxels on the lattice: cell * sqrt(2) / 2.
  double max_error_m() const { return cell_m_ * 0.7071067811865476; }
  int cells_x() const { return nx_; }
  int cells_y() const { return ny_; }
  /// Voxels that fell inside the grid and within the cap of the plane.
  std::size_t voxels_used() const { return voxels_used_; }
  std::size_t points_rejected() const { return points_rejected_; }

 private:
  CollisionGridOptions options_;
  double resolution_m_ = 0.2;
  double cell_m_ = 0.1;
  double height_w_m_ = 0.0;
  Eigen::Vector2d centre_xy_w_m_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d origin_xy_w_m_ = Eigen::Vector2d::Zero();  ///< centre of cell (0, 0)
  int nx_ = 0, ny_ = 0;
  std::vector<float> clearance_;  ///< row-major (y rows), capped distance at cell centres, m
  std::size_t voxels_used_ = 0, points_rejected_ = 0;
};

/// Reference: capped 3D distance from p to the nearest point, by brute force (for tests).
float brute_force_clearance_m(const std::vector<Eigen::Vector3f>& occupied_w_m, const Eigen::Vector3d& p_w_m, double cap_m);

}  // namespace mav::planner
