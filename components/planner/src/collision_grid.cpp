#include "mav_planner/collision_grid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace mav::planner {

namespace {

constexpr const char* kOptionsName = "planner::CollisionGridOptions";

/// One pass of the 1D squared-distance transform of a sampled function (Felzenszwalb &
/// Huttenlocher 2012, "Distance transforms of sampled functions"): in index units,
///     out[q] = min_p (q - p)^2 + f[p],
/// over the `n` values at f[0], f[stride], ... in place. The lower envelope of the parabolas
/// rooted at every p is built left to right (v: roots, z: where each takes over), then read off.
void distance_transform_1d(float* f, int n, int stride, std::vector<float>& in, std::vector<int>& v,
                           std::vector<double>& z) {
  for (int q = 0; q < n; ++q) in[q] = f[static_cast<std::ptrdiff_t>(q) * stride];
  int k = 0;
  v[0] = 0;
  z[0] = -std::numeric_limits<double>::infinity();
  z[1] = std::numeric_limits<double>::infinity();
  for (int q = 1; q < n; ++q) {
    const double fq = static_cast<double>(in[q]) + static_cast<double>(q) * q;
    double s = 0.0;
    for (;;) {
      const int p = v[k];
      s = (fq - (static_cast<double>(in[p]) + static_cast<double>(p) * p)) / (2.0 * (q - p));
      if (s > z[k]) break;
      --k;  // z[0] = -inf, so k never goes below 0
    }
    ++k;
    v[k] = q;
    z[k] = s;
    z[k + 1] = std::numeric_limits<double>::infinity();
  }
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (z[k + 1] < q) ++k;
    const double d = q - v[k];
    f[static_cast<std::ptrdiff_t>(q) * stride] = static_cast<float>(d * d + in[v[k]]);
  }
}

}  // namespace

void CollisionGridOptions::validate() const {
  config::check_in_range(kOptionsName, "half_extent_m", half_extent_m, {0.0, 100.0}, true);
  config::check_in_range(kOptionsName, "clearance_cap_m", clearance_cap_m, {0.0, 20.0}, true);
  config::check_in_range(kOptionsName, "max_cell_m", max_cell_m, {0.005, 2.0});
}

CollisionGridOptions CollisionGridOptions::from_config(const config::Node& n) {
  CollisionGridOptions o;
  if (n.is_null()) return o;
  n.reject_unknown_keys({"half_extent_m", "clearance_cap_m", "max_cell_m"});
  o.half_extent_m = n.get_double("half_extent_m", o.half_extent_m, {1e-6, 100.0});
  o.clearance_cap_m = n.get_double("clearance_cap_m", o.clearance_cap_m, {1e-6, 20.0});
  o.max_cell_m = n.get_double("max_cell_m", o.max_cell_m, {0.005, 2.0});
  o.validate();
  return o;
}

CollisionGrid::CollisionGrid() : CollisionGrid({}, 0.2, Eigen::Vector3d::Zero()) {}

CollisionGrid::CollisionGrid(const std::vector<Eigen::Vector3f>& occupied_w_m, double resolution_m,
                             const Eigen::Vector3d& centre_w_m, const CollisionGridOptions& options)
    : options_(options), resolution_m_(resolution_m) {
  options_.validate();
  if (!(resolution_m > 0.0 && resolution_m <= 10.0)) {
    throw std::invalid_argument("CollisionGrid: resolution_m " + config::format_number(resolution_m) +
                                " outside (0, 10]");
  }
  if (!centre_w_m.allFinite()) throw std::invalid_argument("CollisionGrid: centre_w_m is not finite");
  const int k = std::max(1, static_cast<int>(std::ceil(resolution_m / options_.max_cell_m - 1e-9)));
  cell_m_ = resolution_m / k;
  height_w_m_ = centre_w_m.z();
  centre_xy_w_m_ = centre_w_m.head<2>();
  const double cap = options_.clearance_cap_m;
  const double extent = options_.half_extent_m + cap;

  // Lay the grid on the voxels' lattice: its phase from the first finite voxel.
  Eigen::Vector2d phase = centre_xy_w_m_ - Eigen::Vector2d::Constant(extent);
  for (const Eigen::Vector3f& p : occupied_w_m) {
    if (p.allFinite()) {
      phase = p.head<2>().cast<double>();
      break;
    }
  }
  for (int a = 0; a < 2; ++a) {
    origin_xy_w_m_[a] = phase[a] + cell_m_ * std::floor((centre_xy_w_m_[a] - extent - phase[a]) / cell_m_);
  }
  nx_ = static_cast<int>(std::ceil((centre_xy_w_m_.x() + extent - origin_xy_w_m_.x()) / cell_m_)) + 1;
  ny_ = static_cast<int>(std::ceil((centre_xy_w_m_.y() + extent - origin_xy_w_m_.y()) / cell_m_)) + 1;

  // Sampled function in cell units: f = (dz / cell)^2 of the lowest |dz| voxel per column,
  // (cap / cell)^2 where there is none (which makes the transform's result capped).
  const double inv_cell = 1.0 / cell_m_;
  const float f_cap = static_cast<float>(cap * cap * inv_cell * inv_cell);
  std::vector<float> f(static_cast<std::size_t>(nx_) * ny_, f_cap);
  std::vector<char> row_has_seed(ny_, 0);
  for (const Eigen::Vector3f& p : occupied_w_m) {
    if (!p.allFinite()) {
      ++points_rejected_;
      continue;
    }
    const double dz = p.z() - height_w_m_;
    if (std::abs(dz) >= cap) continue;
    const long ix = std::lround((p.x() - origin_xy_w_m_.x()) * inv_cell);
    const long iy = std::lround((p.y() - origin_xy_w_m_.y()) * inv_cell);
    if (ix < 0 || iy < 0 || ix >= nx_ || iy >= ny_) continue;
    float& cell = f[static_cast<std::size_t>(iy) * nx_ + ix];
    cell = std::min(cell, static_cast<float>(dz * dz * inv_cell * inv_cell));
    row_has_seed[iy] = 1;
    ++voxels_used_;
  }

  // Rows without a seed stay at the cap (the transform of a constant is that constant); columns
  // are all transformed since rows spread seeds into them.
  const int n_max = std::max(nx_, ny_);
  std::vector<float> in(n_max);
  std::vector<int> v(n_max);
  std::vector<double> z(n_max + 1);
  for (int iy = 0; iy < ny_; ++iy) {
    if (row_has_seed[iy]) distance_transform_1d(&f[static_cast<std::size_t>(iy) * nx_], nx_, 1, in, v, z);
  }
  if (voxels_used_ > 0) {
    for (int ix = 0; ix < nx_; ++ix) distance_transform_1d(&f[ix], ny_, nx_, in, v, z);
  }
  clearance_.resize(f.size());
  const float cap_f = static_cast<float>(cap);
  for (std::size_t i = 0; i < f.size(); ++i) {
    clearance_[i] = std::min(cap_f, static_cast<float>(std::sqrt(static_cast<double>(f[i])) * cell_m_));
  }
}

bool CollisionGrid::contains(double x_w_m, double y_w_m) const {
  return std::abs(x_w_m - centre_xy_w_m_.x()) <= options_.half_extent_m &&
         std::abs(y_w_m - centre_xy_w_m_.y()) <= options_.half_extent_m;
}

float CollisionGrid::clearance_m(double x_w_m, double y_w_m) const {
  if (!contains(x_w_m, y_w_m)) return 0.0f;  // also false for NaN
  const double u = (x_w_m - origin_xy_w_m_.x()) / cell_m_;
  const double w = (y_w_m - origin_xy_w_m_.y()) / cell_m_;
  // The square lies a cap's width inside the grid, so both neighbours exist.
  const int ix = static_cast<int>(std::floor(u));
  const int iy = static_cast<int>(std::floor(w));
  const float tx = static_cast<float>(u - ix);
  const float ty = static_cast<float>(w - iy);
  const float* r0 = &clearance_[static_cast<std::size_t>(iy) * nx_ + ix];
  const float* r1 = r0 + nx_;
  const float a = r0[0] + tx * (r0[1] - r0[0]);
  const float b = r1[0] + tx * (r1[1] - r1[0]);
  return a + ty * (b - a);
}

float brute_force_clearance_m(const std::vector<Eigen::Vector3f>& occupied_w_m, const Eigen::Vector3d& p_w_m, double cap_m) {
  double best = cap_m;
  for (const Eigen::Vector3f& v : occupied_w_m) {
    if (!v.allFinite()) continue;
    best = std::min(best, (v.cast<double>() - p_w_m).norm());
  }
  return static_cast<float>(best);
}

}  // namespace mav::planner
