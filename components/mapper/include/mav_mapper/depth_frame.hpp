#pragma once
// One semi-dense depth map as the mapper takes it: per-pixel inverse depth and its variance
// (the direct VO's keyframe map, Sec. IV-A) and the camera that saw it, placed in the world.
#include <cstdint>
#include <string>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

namespace mav::mapper {

struct DepthFrame {
  std::int64_t t_ns = 0;  ///< camera frame stamp
  int width = 0, height = 0;
  /// Pinhole intrinsics of the (undistorted) image, pixels.
  double fx_px = 0.0, fy_px = 0.0, cx_px = 0.0, cy_px = 0.0;
  /// CV_32FC1 inverse depth mu, 1/m; 0 or NaN = no estimate.
  cv::Mat inv_depth_per_m;
  /// CV_32FC1 variance sigma^2 of mu, (1/m)^2; 0 or NaN = no estimate.
  cv::Mat inv_depth_var;
  /// Camera pose, p_world = T_world_cam p_cam; camera x right, y down, z forward.
  Eigen::Isometry3d T_world_cam = Eigen::Isometry3d::Identity();
};

/// "" when the frame can be inserted, else why not: a size other than the camera's
/// (expected_width x expected_height; 0 = not checked), matrices of the wrong type or size,
/// non-finite or non-positive focal lengths, a non-finite or negative principal point, a pose
/// that is not a finite rigid transform.
std::string check_depth_frame(const DepthFrame& frame, int expected_width = 0, int expected_height = 0);

}  // namespace mav::mapper
