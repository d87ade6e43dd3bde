#include "mav_runtime/validators.hpp"

#include <cmath>

namespace mav::runtime {

namespace {

constexpr double kMaxAngularRateRadps = 35.0;   // ~2000 deg/s, the largest MEMS gyro range
constexpr double kMaxAccelerationMps2 = 160.0;  // 16 g, the largest common accelerometer range

bool finite3(double x, double y, double z) { return std::isfinite(x) && std::isfinite(y) && std::isfinite(z); }

}  // namespace

std::uint32_t bytes_per_pixel(const std::string& encoding) {
  if (encoding == "mono8" || encoding == "8UC1") return 1;
  if (encoding == "mono16" || encoding == "16UC1") return 2;
  if (encoding == "rgb8" || encoding == "bgr8" || encoding == "8UC3") return 3;
  if (encoding == "rgba8" || encoding == "bgra8" || encoding == "8UC4" || encoding == "32FC1") return 4;
  return 0;
}

std::optional<std::string> check_image(const sensor_msgs::msg::Image& image) {
  const std::uint32_t bpp = bytes_per_pixel(image.encoding());
  if (bpp == 0) return "unknown encoding '" + image.encoding() + "'";
  if (image.width() == 0 || image.height() == 0) return "empty image";
  if (image.width() > 16384 || image.height() > 16384) return "image larger than 16384 pixels on a side";
  if (image.step() < image.width() * bpp) {
    return "step " + std::to_string(image.step()) + " < width * " + std::to_string(bpp);
  }
  const std::uint64_t expected = static_cast<std::uint64_t>(image.step()) * image.height();
  if (image.data().size() != expected) {
    return "data has " + std::to_string(image.data().size()) + " bytes, step * height = " + std::to_string(expected);
  }
  return std::nullopt;
}

std::optional<std::string> check_compressed_image(const sensor_msgs::msg::CompressedImage& image) {
  const auto& d = image.data();
  if (d.size() < 4) return "compressed image shorter than 4 bytes";
  const bool jpeg = d[0] == 0xFF && d[1] == 0xD8;
  const bool png = d[0] == 0x89 && d[1] == 'P' && d[2] == 'N' && d[3] == 'G';
  if (image.format().find("jpeg") != std::string::npos || image.format().find("jpg") != std::string::npos) {
    if (!jpeg) return "format says jpeg but data has no JPEG signature";
  } else if (image.format().find("png") != std::string::npos) {
    if (!png) return "format says png but data has no PNG signature";
  } else {
    return "unknown format '" + image.format() + "'";
  }
  return std::nullopt;
}

std::optional<std::string> check_imu(const sensor_msgs::msg::Imu& imu) {
  const auto& w = imu.angular_velocity();
  const auto& a = imu.linear_acceleration();
  if (!finite3(w.x(), w.y(), w.z())) return "angular_velocity is not finite";
  if (!finite3(a.x(), a.y(), a.z())) return "linear_acceleration is not finite";
  if (std::sqrt(w.x() * w.x() + w.y() * w.y() + w.z() * w.z()) > kMaxAngularRateRadps) {
    return "angular rate above 35 rad/s";
  }
  if (std::sqrt(a.x() * a.x() + a.y() * a.y() + a.z() * a.z()) > kMaxAccelerationMps2) {
    return "acceleration above 160 m/s^2";
  }
  return std::nullopt;
}

std::optional<std::string> check_camera_info(const sensor_msgs::msg::CameraInfo& info) {
  if (info.width() == 0 || info.height() == 0) return "empty image size";
  // Larger than any camera this system flies: a size from a corrupt sample would become the size
  // every later image and depth map is checked against (the mapper took 10841x60278 from one).
  if (info.width() > kMaxCameraSidePx || info.height() > kMaxCameraSidePx) {
    return "image size " + std::to_string(info.width()) + "x" + std::to_string(info.height()) + " above " +
           std::to_string(kMaxCameraSidePx) + " px a side";
  }
  for (double v : info.k()) {
    if (!std::isfinite(v)) return "intrinsics are not finite";
  }
  for (double v : info.d()) {
    if (!std::isfinite(v)) return "distortion is not finite";
  }
  if (info.d().size() > 16) return std::to_string(info.d().size()) + " distortion coefficients (at most 16)";
  const auto& k = info.k();
  if (k[0] <= 0 || k[4] <= 0) return "focal lengths must be positive";
  // K = [fx s cx; 0 fy cy; 0 0 1] (REP 104): the bottom row is exact in every real calibration.
  if (k[3] != 0.0 || k[6] != 0.0 || k[7] != 0.0 || k[8] != 1.0) return "K is not [fx s cx; 0 fy cy; 0 0 1]";
  const double w = static_cast<double>(info.width()), h = static_cast<double>(info.height());
  if (k[2] < 0.0 || k[2] > w || k[5] < 0.0 || k[5] > h) return "principal point outside the image";
  // A field of view below ~0.06 degrees or focal lengths far apart is no camera either.
  if (k[0] > 1000.0 * w || k[4] > 1000.0 * h || k[0] > 10.0 * k[4] || k[4] > 10.0 * k[0]) {
    return "focal lengths fx " + std::to_string(k[0]) + ", fy " + std::to_string(k[4]) + " px implausible for " +
           std::to_string(info.width()) + "x" + std::to_string(info.height());
  }
  return std::nullopt;
}

std::optional<std::string> check_not_ahead(std::int64_t t_ns, std::int64_t now_ns, std::int64_t max_ahead_ns) {
  if (t_ns <= now_ns) return std::nullopt;
  // In uint64: t_ns - now_ns can exceed INT64_MAX (a stamp near +2^63, a clock near -2^63).
  const std::uint64_t ahead_ns = static_cast<std::uint64_t>(t_ns) - static_cast<std::uint64_t>(now_ns);
  if (max_ahead_ns >= 0 && ahead_ns <= static_cast<std::uint64_t>(max_ahead_ns)) return std::nullopt;
  return "stamped " + std::to_string(ahead_ns / 1'000'000) + " ms ahead of this component's clock";
}

std::optional<std::string> check_clock(const rosgraph_msgs::msg::Clock& clock) {
  if (clock.clock().sec() < 0) return "negative time";
  if (clock.clock().nanosec() >= 1'000'000'000u) return "nanosec " + std::to_string(clock.clock().nanosec()) + " >= 1e9";
  return std::nullopt;
}

std::optional<std::string> check_range(const sensor_msgs::msg::Range& range) {
  if (!std::isfinite(range.min_range()) || !std::isfinite(range.max_range()) || range.min_range() < 0 ||
      range.max_range() <= range.min_range()) {
    return "range limits are not 0 <= min < max";
  }
  // REP 117: NaN is the sensor saying "no valid reading" (a dropout), -inf too close, +inf no
  // return; all three are well-formed messages that consumers handle (the state estimator
  // coasts and counts dropouts), so none of them is refused here.
  return std::nullopt;
}

bool StampOrder::follows(std::int64_t last_ns, std::int64_t t_ns) const {
  if (t_ns <= last_ns) return false;
  // t_ns > last_ns here, so the difference is positive, but it can exceed INT64_MAX (a stamp
  // near +2^63 after one near -2^63): taken in uint64, where it always fits (found by
  // tests/fuzz/fuzz_validators.cpp; the signed subtraction overflowed).
  const std::uint64_t ahead_ns = static_cast<std::uint64_t>(t_ns) - static_cast<std::uint64_t>(last_ns);
  return max_jump_ns_ >= 0 && ahead_ns <= static_cast<std::uint64_t>(max_jump_ns_);
}

std::optional<std::string> StampOrder::check(std::int64_t t_ns) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (any_ && t_ns == last_ns_ && repeat_ == Repeat::kAccept) return std::nullopt;
  if (!any_ || follows(last_ns_, t_ns)) {
    any_ = true;
    last_ns_ = t_ns;
    other_count_ = 0;
    return std::nullopt;
  }
  // Refused: does it continue the refused samples' own timeline? On a stream that repeats
  // stamps (Repeat::kAccept: the estimator's camera-update state carries its IMU state's stamp,
  // every 4th sample) a repeat neither extends nor breaks that timeline; counted as a break, it
  // kept the streak below 4 for ever and a stream locked out behind one bad stamp never
  // re-anchored.
  if (repeat_ == Repeat::kAccept && other_count_ > 0 && t_ns == other_last_ns_) {
    return "stamp " + std::to_string(t_ns) + " ns repeats a refused one (the last accepted: " + std::to_string(last_ns_) + ")";
  }
  other_count_ = other_count_ > 0 && follows(other_last_ns_, t_ns) ? other_count_ + 1 : 1;
  other_last_ns_ = t_ns;
  if (reanchor_after_ > 0 && other_count_ >= reanchor_after_) {
    last_ns_ = t_ns;
    other_count_ = 0;
    return std::nullopt;
  }
  if (t_ns <= last_ns_) {
    return "stamp " + std::to_string(t_ns) + " ns is not newer than the last one (" + std::to_string(last_ns_) + ")";
  }
  const std::uint64_t ahead_ns = static_cast<std::uint64_t>(t_ns) - static_cast<std::uint64_t>(last_ns_);
  return "stamp jumps " + std::to_string(ahead_ns / 1'000'000) + " ms ahead";
}

}  // namespace mav::runtime
