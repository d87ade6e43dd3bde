#include "mav_mapper/true_depth.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace mav::mapper {

void set_inverse_depth_from_truth(const cv::Mat& depth_m, double relative_sigma, DepthFrame& frame) {
  if (depth_m.type() != CV_32FC1) {
    throw std::invalid_argument("set_inverse_depth_from_truth: the true depth must be CV_32FC1 metres, got type " +
                                std::to_string(depth_m.type()));
  }
  if (!(relative_sigma >= 0.0 && relative_sigma <= 0.5)) {
    throw std::invalid_argument("set_inverse_depth_from_truth: relative_sigma " + std::to_string(relative_sigma) +
                                " is outside [0, 0.5]");
  }
  frame.inv_depth_per_m = cv::Mat(depth_m.size(), CV_32FC1, cv::Scalar(0.0f));
  frame.inv_depth_var = cv::Mat(depth_m.size(), CV_32FC1, cv::Scalar(0.0f));
  const double var_per_mu2 = relative_sigma * relative_sigma;
  for (int v = 0; v < depth_m.rows; ++v) {
    const float* z = depth_m.ptr<float>(v);
    float* inv = frame.inv_depth_per_m.ptr<float>(v);
    float* var = frame.inv_depth_var.ptr<float>(v);
    for (int u = 0; u < depth_m.cols; ++u) {
      if (!(std::isfinite(z[u]) && z[u] > 0.0f)) continue;
      const double mu = 1.0 / z[u];
      inv[u] = static_cast<float>(mu);
      var[u] = relative_sigma > 0.0 ? static_cast<float>(var_per_mu2 * mu * mu) : 1e-12f;
    }
  }
}

}  // namespace mav::mapper
