#pragma once
// Filling the ROS 2-layout messages the sensors component publishes (shared by its backends).
#include <opencv2/core.hpp>

#include "mav_sensors/euroc_calibration.hpp"
#include "mav_sensors/euroc_records.hpp"
#include "mav_sensors/sim_imu.hpp"
#include "mav_world/pinhole_camera.hpp"
#include "sensor_msgs.h"

namespace mav::sensors {

builtin_interfaces::msg::Time to_stamp(std::int64_t t_ns);

/// mono8 or 32FC1 image message from a CV_8UC1 / CV_32FC1 matrix, rows copied densely.
sensor_msgs::msg::Image to_image_msg(const cv::Mat& image, std::int64_t t_ns, const std::string& frame_id);
/// 16UC1 depth image in millimetres (REP 118; 0 = no measurement: sky, beyond 65.535 m) from a
/// CV_32FC1 z depth in metres: half the bytes of 32FC1, which matters at 15 Hz of 640x480.
sensor_msgs::msg::Image to_depth_mm_msg(const cv::Mat& depth_m, std::int64_t t_ns, const std::string& frame_id);
/// JPEG-compressed image message; quality in [1, 100].
sensor_msgs::msg::CompressedImage to_jpeg_msg(const cv::Mat& image, std::int64_t t_ns, const std::string& frame_id,
                                              int quality);

/// CameraInfo of a calibrated EuRoC camera (radial-tangential as plumb_bob with k3 = 0).
sensor_msgs::msg::CameraInfo to_camera_info(const CameraCalibration& cam, const std::string& frame_id);
/// CameraInfo of an ideal pinhole (simulated camera: no distortion).
sensor_msgs::msg::CameraInfo to_camera_info(const world::PinholeCamera& cam, const std::string& frame_id);

/// Imu message; per-sample white-noise variances from continuous densities (density^2 * rate).
sensor_msgs::msg::Imu to_imu_msg(const ImuSample& s, std::int64_t t_ns, const std::string& frame_id,
                                 double gyro_variance, double accel_variance);

}  // namespace mav::sensors
