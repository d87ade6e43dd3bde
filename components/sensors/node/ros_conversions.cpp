#include "ros_conversions.hpp"

#include "mav_sensors/depth_u16.hpp"

#include <opencv2/imgcodecs.hpp>

#include <cstring>

namespace mav::sensors {

builtin_interfaces::msg::Time to_stamp(std::int64_t t_ns) {
  builtin_interfaces::msg::Time t;
  t.sec(static_cast<std::int32_t>(t_ns / 1'000'000'000LL));
  t.nanosec(static_cast<std::uint32_t>(t_ns % 1'000'000'000LL));
  return t;
}

sensor_msgs::msg::Image to_image_msg(const cv::Mat& image, std::int64_t t_ns, const std::string& frame_id) {
  sensor_msgs::msg::Image msg;
  msg.header().stamp(to_stamp(t_ns));
  msg.header().frame_id(frame_id);
  msg.height(static_cast<std::uint32_t>(image.rows));
  msg.width(static_cast<std::uint32_t>(image.cols));
  msg.encoding(image.type() == CV_32FC1 ? "32FC1" : "mono8");
  const std::size_t row_bytes = image.cols * image.elemSize();
  msg.step(static_cast<std::uint32_t>(row_bytes));
  msg.data().resize(row_bytes * image.rows);
  for (int r = 0; r < image.rows; ++r) std::memcpy(msg.data().data() + r * row_bytes, image.ptr(r), row_bytes);
  return msg;
}

sensor_msgs::msg::Image to_depth_mm_msg(const cv::Mat& depth_m, std::int64_t t_ns, const std::string& frame_id) {
  cv::Mat mm;
  encode_depth_u16(depth_m, 1000.0, mm);
  sensor_msgs::msg::Image msg = to_image_msg(mm, t_ns, frame_id);
  msg.encoding("16UC1");
  return msg;
}

sensor_msgs::msg::CompressedImage to_jpeg_msg(const cv::Mat& image, std::int64_t t_ns, const std::string& frame_id,
                                              int quality) {
  sensor_msgs::msg::CompressedImage msg;
  msg.header().stamp(to_stamp(t_ns));
  msg.header().frame_id(frame_id);
  msg.format("mono8; jpeg compressed ");
  std::vector<std::uint8_t> bytes;
  cv::imencode(".jpg", image, bytes, {cv::IMWRITE_JPEG_QUALITY, quality});
  msg.data(std::move(bytes));
  return msg;
}

namespace {

void fill_pinhole(sensor_msgs::msg::CameraInfo& info, double fx, double fy, double cx, double cy) {
  info.k({fx, 0, cx, 0, fy, cy, 0, 0, 1});
  info.r({1, 0, 0, 0, 1, 0, 0, 0, 1});
  info.p({fx, 0, cx, 0, 0, fy, cy, 0, 0, 0, 1, 0});
}

}  // namespace

sensor_msgs::msg::CameraInfo to_camera_info(const CameraCalibration& cam, const std::string& frame_id) {
  sensor_msgs::msg::CameraInfo info;
  info.header().frame_id(frame_id);
  info.width(static_cast<std::uint32_t>(cam.width_px));
  info.height(static_cast<std::uint32_t>(cam.height_px));
  info.distortion_model(cam.distortion_model == "equidistant" ? "equidistant" : "plumb_bob");
  std::vector<double> d = cam.distortion_coefficients;
  if (info.distortion_model() == "plumb_bob") d.resize(5, 0.0);
  info.d(d);
  fill_pinhole(info, cam.fx_px, cam.fy_px, cam.cx_px, cam.cy_px);
  return info;
}

sensor_msgs::msg::CameraInfo to_camera_info(const world::PinholeCamera& cam, const std::string& frame_id) {
  sensor_msgs::msg::CameraInfo info;
  info.header().frame_id(frame_id);
  info.width(static_cast<std::uint32_t>(cam.width_px));
  info.height(static_cast<std::uint32_t>(cam.height_px));
  info.distortion_model("plumb_bob");
  info.d({0, 0, 0, 0, 0});
  fill_pinhole(info, cam.fx_px, cam.fy_px, cam.cx_px, cam.cy_px);
  return info;
}

sensor_msgs::msg::Imu to_imu_msg(const ImuSample& s, std::int64_t t_ns, const std::string& frame_id,
                                 double gyro_variance, double accel_variance) {
  sensor_msgs::msg::Imu msg;
  msg.header().stamp(to_stamp(t_ns));
  msg.header().frame_id(frame_id);
  msg.orientation_covariance()[0] = -1.0;  // REP 145: no orientation estimate
  msg.angular_velocity().x(s.gyro_radps.x());
  msg.angular_velocity().y(s.gyro_radps.y());
  msg.angular_velocity().z(s.gyro_radps.z());
  msg.linear_acceleration().x(s.accel_mps2.x());
  msg.linear_acceleration().y(s.accel_mps2.y());
  msg.linear_acceleration().z(s.accel_mps2.z());
  msg.angular_velocity_covariance({gyro_variance, 0, 0, 0, gyro_variance, 0, 0, 0, gyro_variance});
  msg.linear_acceleration_covariance({accel_variance, 0, 0, 0, accel_variance, 0, 0, 0, accel_variance});
  return msg;
}

}  // namespace mav::sensors
