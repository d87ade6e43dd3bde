#include "mav_direct_vo/scale_estimator.hpp"

#include <cmath>
#include <numeric>

namespace mav::direct_vo {

ScaleEstimator::ScaleEstimator(const ScaleEstimatorOptions& options, double initial_scale)
    : options_(options), scale_(initial_scale) {}

void ScaleEstimator::reset(double scale) {
  scale_ = scale;
  quotients_.clear();
}

void ScaleEstimator::change_unit(double s) {
  if (!std::isfinite(s) || !(s > 0.0)) return;
  for (double& q : quotients_) q /= s;
  scale_ /= s;
}

bool ScaleEstimator::add_interval(const Eigen::Vector3d& x, const Eigen::Vector3d& y) {
  const double nx = x.norm(), ny = y.norm();
  if (!std::isfinite(nx) || !std::isfinite(ny) || ny < options_.min_distance_m || nx <= 1e-9) return false;
  const double q = ny / nx;
  if (q > options_.max_ratio * scale_ || q < scale_ / options_.max_ratio) return false;
  quotients_.push_back(q);
  while (static_cast<int>(quotients_.size()) > options_.window) quotients_.pop_front();
  const double mean = std::accumulate(quotients_.begin(), quotients_.end(), 0.0) / static_cast<double>(quotients_.size());
  scale_ += options_.lowpass_alpha * (mean - scale_);
  ++count_;
  return true;
}

}  // namespace mav::direct_vo
