#pragma once
// Metric z depth as 16-bit integers: the convention of TUM RGB-D and EuRoC depth PNGs (scale 5000
// or 1000 per metre) and of ROS depth images (REP 118: 16UC1 in millimetres, 0 = no measurement).
#include <cstddef>

#include <opencv2/core.hpp>

namespace mav::sensors {

/// What encode_depth_u16 wrote: pixels with a finite positive depth, and those of them beyond
/// the 16-bit range (written as 0).
struct DepthU16Counts {
  std::size_t valid = 0;
  std::size_t beyond_range = 0;
};

/// depth_m (CV_32FC1 z depth, +inf for sky) into `out` (CV_16UC1): round(z x scale), 0 for sky,
/// invalid or out of the 16-bit range (the "no measurement" of TUM, REP 118 and our EuRoC depth0;
/// a clamped value would be a wrong depth).
DepthU16Counts encode_depth_u16(const cv::Mat& depth_m, double scale, cv::Mat& out);

}  // namespace mav::sensors
