#include "mav_sensors/depth_u16.hpp"

#include <cmath>
#include <cstdint>

namespace mav::sensors {

DepthU16Counts encode_depth_u16(const cv::Mat& depth_m, double scale, cv::Mat& out) {
  DepthU16Counts counts;
  out.create(depth_m.size(), CV_16UC1);
  for (int r = 0; r < depth_m.rows; ++r) {
    const float* in = depth_m.ptr<float>(r);
    auto* row = out.ptr<std::uint16_t>(r);
    for (int c = 0; c < depth_m.cols; ++c) {
      const double z = in[c];
      if (!(std::isfinite(z) && z > 0.0)) {
        row[c] = 0;
        continue;
      }
      ++counts.valid;
      const double v = std::round(z * scale);
      if (v > 65535.0) ++counts.beyond_range;
      row[c] = v > 65535.0 || v < 1.0 ? 0 : static_cast<std::uint16_t>(v);
    }
  }
  return counts;
}

}  // namespace mav::sensors
