#include "mav_msgconv/sensor_conversions.hpp"

#include <cmath>
#include <cstring>
#include <limits>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace mav::msgconv {

std::int64_t stamp_ns(const builtin_interfaces::msg::Time& stamp) {
  return static_cast<std::int64_t>(stamp.sec()) * 1'000'000'000 + static_cast<std::int64_t>(stamp.nanosec());
}

namespace {

/// Wraps the message's rows (step may exceed width * bpp) without copying.
cv::Mat wrap(const sensor_msgs::msg::Image& msg, int type) {
  return cv::Mat(static_cast<int>(msg.height()), static_cast<int>(msg.width()), type,
                 const_cast<std::uint8_t*>(msg.data().data()), msg.step());
}

bool fits(const sensor_msgs::msg::Image& msg, std::size_t bytes_per_pixel) {
  return msg.width() > 0 && msg.height() > 0 && msg.step() >= msg.width() * bytes_per_pixel &&
         msg.data().size() >= static_cast<std::size_t>(msg.step()) * msg.height();
}

}  // namespace

ImageResult to_gray_or_float(const sensor_msgs::msg::Image& msg) {
  ImageResult r;
  const std::string& enc = msg.encoding();
  if (enc == "mono8") {
    if (!fits(msg, 1)) return {{}, "mono8 image data shorter than step * height"};
    r.image = wrap(msg, CV_8UC1).clone();
  } else if (enc == "rgb8" || enc == "bgr8") {
    if (!fits(msg, 3)) return {{}, enc + " image data shorter than step * height"};
    cv::cvtColor(wrap(msg, CV_8UC3), r.image, enc == "rgb8" ? cv::COLOR_RGB2GRAY : cv::COLOR_BGR2GRAY);
  } else if (enc == "32FC1") {
    if (!fits(msg, 4)) return {{}, "32FC1 image data shorter than step * height"};
    if (msg.is_bigendian()) return {{}, "big-endian 32FC1 is not supported"};
    r.image = wrap(msg, CV_32FC1).clone();
  } else if (enc == "16UC1") {
    // REP 118 depth: millimetres, 0 = no measurement (NaN here, as the depth PNGs read).
    if (!fits(msg, 2)) return {{}, "16UC1 image data shorter than step * height"};
    if (msg.is_bigendian()) return {{}, "big-endian 16UC1 is not supported"};
    const cv::Mat mm = wrap(msg, CV_16UC1);
    r.image.create(mm.size(), CV_32FC1);
    for (int v = 0; v < mm.rows; ++v) {
      const auto* in = mm.ptr<std::uint16_t>(v);
      float* out = r.image.ptr<float>(v);
      for (int u = 0; u < mm.cols; ++u)
        out[u] = in[u] == 0 ? std::numeric_limits<float>::quiet_NaN() : 0.001f * static_cast<float>(in[u]);
    }
  } else {
    r.error = "encoding '" + enc + "' is not mono8, rgb8, bgr8, 32FC1 or 16UC1";
  }
  return r;
}

ImageResult decode_to_gray(const sensor_msgs::msg::CompressedImage& msg) {
  ImageResult r;
  if (msg.data().empty()) return {{}, "empty compressed image"};
  try {
    const cv::Mat buffer(1, static_cast<int>(msg.data().size()), CV_8UC1, const_cast<std::uint8_t*>(msg.data().data()));
    r.image = cv::imdecode(buffer, cv::IMREAD_GRAYSCALE);
  } catch (const cv::Exception& e) {
    return {{}, std::string("cannot decode: ") + e.what()};
  }
  if (r.image.empty()) r.error = "cannot decode the " + msg.format() + " data";
  return r;
}

bool CameraModel::has_distortion() const {
  for (const double d : distortion) {
    if (d != 0.0) return true;
  }
  return false;
}

std::optional<CameraModel> to_camera_model(const sensor_msgs::msg::CameraInfo& msg, std::string& error) {
  const auto& k = msg.k();
  CameraModel m;
  m.width_px = static_cast<int>(msg.width());
  m.height_px = static_cast<int>(msg.height());
  m.fx_px = k[0];
  m.fy_px = k[4];
  m.cx_px = k[2];
  m.cy_px = k[5];
  m.distortion_model = msg.distortion_model();
  m.distortion = msg.d();
  for (const double v : k) {
    if (!std::isfinite(v)) {
      error = "camera_info K is not finite";
      return std::nullopt;
    }
  }
  if (m.width_px <= 0 || m.height_px <= 0) {
    error = "camera_info has no image size";
    return std::nullopt;
  }
  if (!(m.fx_px > 0.0 && m.fy_px > 0.0) || k[1] != 0.0 || k[3] != 0.0 || k[6] != 0.0 || k[7] != 0.0 || k[8] != 1.0) {
    error = "camera_info K is not a pinhole matrix [fx 0 cx; 0 fy cy; 0 0 1]";
    return std::nullopt;
  }
  if (m.has_distortion() && m.distortion_model != "plumb_bob" && m.distortion_model != "radial-tangential") {
    error = "distortion model '" + m.distortion_model + "' is not plumb_bob (radial-tangential)";
    return std::nullopt;
  }
  if (m.has_distortion() && m.distortion.size() < 4) {
    error = "plumb_bob distortion needs k1 k2 p1 p2";
    return std::nullopt;
  }
  return m;
}

ImuReading to_imu_reading(const sensor_msgs::msg::Imu& msg) {
  ImuReading r;
  r.t_ns = stamp_ns(msg.header().stamp());
  const auto& w = msg.angular_velocity();
  const auto& a = msg.linear_acceleration();
  r.gyro_radps = Eigen::Vector3d(w.x(), w.y(), w.z());
  r.accel_mps2 = Eigen::Vector3d(a.x(), a.y(), a.z());
  return r;
}

bool RangeReading::valid() const { return std::isfinite(range_m) && range_m >= min_range_m && range_m <= max_range_m; }

RangeReading to_range_reading(const sensor_msgs::msg::Range& msg) {
  RangeReading r;
  r.t_ns = stamp_ns(msg.header().stamp());
  r.range_m = msg.range();
  r.min_range_m = msg.min_range();
  r.max_range_m = msg.max_range();
  return r;
}

}  // namespace mav::msgconv
