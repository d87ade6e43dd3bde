#pragma once
// ROS 2-layout sensor messages (idl/sensor_msgs.idl) into the values the algorithm libraries
// take. Every function expects a message the runtime's validators (check_image, check_imu, ...)
// have accepted, and still refuses what it cannot convert with a reason instead of guessing.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "sensor_msgs.h"

namespace mav::msgconv {

std::int64_t stamp_ns(const builtin_interfaces::msg::Time& stamp);

/// An image or a reason it could not be converted.
struct ImageResult {
  cv::Mat image;       ///< CV_8UC1 for camera images, CV_32FC1 metres for 32FC1 and 16UC1 depth
  std::string error;   ///< empty on success
  bool ok() const { return error.empty(); }
};

/// mono8 (copied), rgb8 / bgr8 (to gray), 32FC1 (copied) or 16UC1 millimetre depth (to metres,
/// NaN where 0) into a dense matrix.
ImageResult to_gray_or_float(const sensor_msgs::msg::Image& msg);
/// JPEG / PNG CompressedImage decoded to 8-bit gray.
ImageResult decode_to_gray(const sensor_msgs::msg::CompressedImage& msg);

/// A camera's intrinsics and distortion as CameraInfo carries them.
struct CameraModel {
  int width_px = 0;
  int height_px = 0;
  double fx_px = 0.0, fy_px = 0.0, cx_px = 0.0, cy_px = 0.0;
  std::string distortion_model;    ///< "plumb_bob" (radial-tangential) or "" for none
  std::vector<double> distortion;  ///< k1 k2 p1 p2 [k3]
  bool has_distortion() const;
};
/// Refuses a K that is not a pinhole (zero or non-finite focal length, skew) with a reason.
std::optional<CameraModel> to_camera_model(const sensor_msgs::msg::CameraInfo& msg, std::string& error);

struct ImuReading {
  std::int64_t t_ns = 0;
  Eigen::Vector3d gyro_radps = Eigen::Vector3d::Zero();   ///< body (IMU) frame
  Eigen::Vector3d accel_mps2 = Eigen::Vector3d::Zero();   ///< specific force, body frame
};
ImuReading to_imu_reading(const sensor_msgs::msg::Imu& msg);

/// REP 117 range: value as sent (NaN = no valid measurement, -inf too close, +inf no return).
struct RangeReading {
  std::int64_t t_ns = 0;
  double range_m = 0.0;
  double min_range_m = 0.0;
  double max_range_m = 0.0;
  bool valid() const;
};
RangeReading to_range_reading(const sensor_msgs::msg::Range& msg);

}  // namespace mav::msgconv
