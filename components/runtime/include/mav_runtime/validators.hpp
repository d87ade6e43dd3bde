#pragma once
// Checks a subscriber applies before a sample reaches a node: the same rules for every node
// that reads a standard stream. Each returns the reason a sample must be dropped, or nothing.
#include <cstdint>
#include <mutex>
#include <optional>
#include <string>

#include "rosgraph_msgs.h"
#include "sensor_msgs.h"

namespace mav::runtime {

/// Size, step and encoding of a raw image agree; data holds exactly step * height bytes.
std::optional<std::string> check_image(const sensor_msgs::msg::Image& image);
/// JPEG or PNG with a plausible signature, non-empty.
std::optional<std::string> check_compressed_image(const sensor_msgs::msg::CompressedImage& image);
/// Finite rates and accelerations, within physical bounds (|w| < 35 rad/s, |a| < 160 m/s^2).
std::optional<std::string> check_imu(const sensor_msgs::msg::Imu& imu);
/// Largest image side a camera_info may give, px.
inline constexpr std::uint32_t kMaxCameraSidePx = 16384;
/// A camera that could exist: image size in [1, kMaxCameraSidePx] a side, finite intrinsics
/// with K = [fx s cx; 0 fy cy; 0 0 1], positive and plausible focal lengths, the principal point
/// inside the image, at most 16 finite distortion coefficients.
std::optional<std::string> check_camera_info(const sensor_msgs::msg::CameraInfo& info);
/// A well-formed time (sec >= 0, nanosec < 1e9); the order is the caller's (StampOrder).
std::optional<std::string> check_clock(const rosgraph_msgs::msg::Clock& clock);
/// Limits finite and ordered (0 <= min < max); any range value, as REP 117 gives NaN (no valid
/// reading) and +-inf (too close / no return) a meaning.
std::optional<std::string> check_range(const sensor_msgs::msg::Range& range);

/// Refuses a stamp more than max_ahead_ns after `now_ns` (the receiver's clock): a sample from
/// the future is a corrupt one, and taken it makes every true sample after it "not newer".
std::optional<std::string> check_not_ahead(std::int64_t t_ns, std::int64_t now_ns, std::int64_t max_ahead_ns);

/// Bytes per pixel of a ROS image encoding ("mono8" 1, "rgb8" 3, "mono16" 2, ...); 0 if unknown.
std::uint32_t bytes_per_pixel(const std::string& encoding);

/// Rejects a stamp that is not newer than the last accepted one (duplicated, stale or
/// reordered samples), and one further than `max_jump_ns` ahead of the last. Thread-safe.
///
/// One bad stamp accepted first (a sample decades ahead from a faulty peer, before any good one)
/// would otherwise make every good sample after it "not newer", for ever. So the stamps it
/// refuses are watched too: `reanchor_after` refused samples in a row that form a timeline of
/// their own (each newer than the one before, by no more than max_jump_ns) replace the old one —
/// the same rule lets a restarted source (a simulator back at t = 0) through.
class StampOrder {
 public:
  /// Repeat::kAccept: a stamp equal to the last is let through (streams that send one state
  /// twice, from the camera and the IMU update of the same instant).
  enum class Repeat { kRefuse, kAccept };
  explicit StampOrder(std::int64_t max_jump_ns = 60'000'000'000LL, int reanchor_after = 20,
                      Repeat repeat = Repeat::kRefuse)
      : max_jump_ns_(max_jump_ns), reanchor_after_(reanchor_after), repeat_(repeat) {}
  std::optional<std::string> check(std::int64_t t_ns);
  static std::int64_t to_ns(std::int32_t sec, std::uint32_t nanosec) {
    return static_cast<std::int64_t>(sec) * 1'000'000'000LL + nanosec;
  }

 private:
  std::mutex mutex_;
  /// True when `t_ns` is newer than `last_ns` by no more than max_jump_ns_ (no overflow).
  bool follows(std::int64_t last_ns, std::int64_t t_ns) const;

  std::int64_t max_jump_ns_;
  int reanchor_after_;
  Repeat repeat_;
  bool any_ = false;
  std::int64_t last_ns_ = 0;
  // The refused samples' own timeline: its newest stamp and how many in a row follow it.
  std::int64_t other_last_ns_ = 0;
  int other_count_ = 0;
};

}  // namespace mav::runtime
