#pragma once
// Metric scale of the monocular VO (seed Sec. IV-A, "Scale Estimation"): at regular intervals
// the distance travelled according to the VO, |x_i|, and according to the vehicle's metric
// sensors, |y_i|, give a quotient q_i = |y_i| / |x_i| (metres per VO unit); the raw scale is
// the running arithmetic mean of the last `window` quotients, then a first-order low-pass
//     lambda <- lambda + alpha (mean(q) - lambda)
// removes the sensor noise. Intervals shorter than min_distance_m of metric travel give no
// quotient (a hovering vehicle measures nothing but noise), so the scale then holds.
#include <cstdint>
#include <deque>

#include <Eigen/Core>

namespace mav::direct_vo {

struct ScaleEstimatorOptions {
  int window = 3;
  double lowpass_alpha = 0.5;
  double min_distance_m = 0.15;
  /// Quotients outside [1/max_ratio, max_ratio] times the current scale are outliers.
  double max_ratio = 3.0;
};

class ScaleEstimator {
 public:
  explicit ScaleEstimator(const ScaleEstimatorOptions& options = {}, double initial_scale = 1.0);
  /// One interval: VO displacement x (VO units) and metric displacement y (m). Returns true
  /// when it produced a quotient.
  bool add_interval(const Eigen::Vector3d& x_vo, const Eigen::Vector3d& y_m);
  void reset(double scale);
  /// The VO changed its unit: new unit = s old units (the map was multiplied by s). Quotients
  /// and scale are re-expressed in the new unit (divided by s); nothing is forgotten.
  /// Ignored unless s is finite and positive.
  void change_unit(double s);
  double scale() const { return scale_; }
  /// Quotients in the window now (0 after reset()).
  std::size_t window_fill() const { return quotients_.size(); }
  std::size_t quotient_count() const { return count_; }

 private:
  ScaleEstimatorOptions options_;
  std::deque<double> quotients_;
  double scale_;
  std::size_t count_ = 0;
};

}  // namespace mav::direct_vo
