#include "mav_planner/synthetic_forest.hpp"

#include <cmath>
#include <random>
#include <stdexcept>

namespace mav::planner {

void add_trunk_voxels(const Eigen::Vector2d& c, double radius_m, double z_min_m, double z_max_m, double res,
                      std::vector<Eigen::Vector3f>& out) {
  if (!(res > 0.0) || !(radius_m >= 0.0) || !(z_max_m >= z_min_m) || !c.allFinite()) {
    throw std::invalid_argument("add_trunk_voxels: needs resolution > 0, radius >= 0, z_max >= z_min, finite centre");
  }
  // Every lattice voxel whose centre lies within the trunk radius (at least the voxel holding
  // the axis), as an occupancy map of a trunk would mark it.
  const double reach = radius_m + res;
  const long ix0 = std::lround(std::floor((c.x() - reach) / res)), ix1 = std::lround(std::floor((c.x() + reach) / res));
  const long iy0 = std::lround(std::floor((c.y() - reach) / res)), iy1 = std::lround(std::floor((c.y() + reach) / res));
  const long iz0 = std::lround(std::floor(z_min_m / res)), iz1 = std::lround(std::floor(z_max_m / res));
  const long ax = std::lround(std::floor(c.x() / res)), ay = std::lround(std::floor(c.y() / res));
  for (long ix = ix0; ix <= ix1; ++ix) {
    for (long iy = iy0; iy <= iy1; ++iy) {
      const double x = (ix + 0.5) * res, y = (iy + 0.5) * res;
      const bool axis = ix == ax && iy == ay;
      if (!axis && std::hypot(x - c.x(), y - c.y()) > radius_m) continue;
      for (long iz = iz0; iz <= iz1; ++iz) {
        out.emplace_back(static_cast<float>(x), static_cast<float>(y), static_cast<float>((iz + 0.5) * res));
      }
    }
  }
}

std::vector<std::vector<Eigen::Vector3f>> make_synthetic_forest(const SyntheticForestOptions& o,
                                                                const Eigen::Vector3d& vehicle) {
  if (o.trees < 0 || o.trees > 100000 || !(o.half_extent_m > 0.0) || !(o.clear_radius_m >= 0.0) ||
      !(o.clear_radius_m < o.half_extent_m) || !(o.trunk_radius_min_m >= 0.0) ||
      !(o.trunk_radius_max_m >= o.trunk_radius_min_m) || !(o.height_m > 0.0) || !(o.resolution_m > 0.0) ||
      !(o.hypothesis_shift_fraction >= 0.0 && o.hypothesis_shift_fraction < 1.0) || !vehicle.allFinite()) {
    throw std::invalid_argument("make_synthetic_forest: options out of range");
  }
  std::mt19937 rng(o.seed);
  std::uniform_real_distribution<double> pos(-o.half_extent_m, o.half_extent_m);
  std::uniform_real_distribution<double> rad(o.trunk_radius_min_m, o.trunk_radius_max_m);
  std::vector<std::vector<Eigen::Vector3f>> maps(3);
  const Eigen::Vector2d v = vehicle.head<2>();
  for (int t = 0; t < o.trees; ++t) {
    Eigen::Vector2d c;
    do {
      c = v + Eigen::Vector2d(pos(rng), pos(rng));
    } while ((c - v).norm() < o.clear_radius_m);
    const double r = rad(rng);
    const Eigen::Vector2d away = (c - v) * o.hypothesis_shift_fraction;
    add_trunk_voxels(c, r, 0.0, o.height_m, o.resolution_m, maps[0]);
    add_trunk_voxels(c - away, r, 0.0, o.height_m, o.resolution_m, maps[1]);
    add_trunk_voxels(c + away, r, 0.0, o.height_m, o.resolution_m, maps[2]);
  }
  return maps;
}

}  // namespace mav::planner
