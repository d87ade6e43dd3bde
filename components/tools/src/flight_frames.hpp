#pragma once
// Example frames of a flight for its report, as the seed's Fig. 6: the camera image, the direct
// VO's estimated depth and the true depth side by side, both depths in the paper's inverted jet
// (near red, far blue, black where invalid). The flight harness hands it the JPEG video, the
// simulator's true depth and the VO's depth maps as they arrive; it keeps the last few seconds of
// images and true depth, and when a depth map is due (every `interval_s` of simulation time) it
// composes the triple of that depth map's keyframe. Not thread-safe: the caller locks.
#include <cstdint>
#include <deque>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace mav::tools {

struct FlightFramesOptions {
  double first_s = 8.0;      ///< simulation seconds after the first depth map: the VO has converged
  double interval_s = 30.0;  ///< between two example frames
  std::size_t max_frames = 6;
  double far_m = 15.0;       ///< inverted jet spans 0.5 m .. far_m (the paper evaluates to 15-20 m)
  std::size_t history = 45;  ///< images / true depths kept (3 s at 15 Hz)
};

/// One composed example: image | estimated depth | true depth, with the error figures of it.
struct FlightFrame {
  std::int64_t t_ns = 0;  ///< the keyframe's stamp
  cv::Mat composite_bgr;
  std::size_t valid_pixels = 0;            ///< estimated depth present and true depth finite
  double median_abs_rel_error = 0.0;       ///< |est - true| / true over them
};

class FlightFrames {
 public:
  explicit FlightFrames(FlightFramesOptions options = {}) : options_(options) {}

  /// Whether an image or true depth of stamp t_ns may still be needed (not all done, and not
  /// older than the history before the next example is due): the caller skips copying the rest.
  bool wants(std::int64_t t_ns) const;
  void on_jpeg(std::int64_t t_ns, std::vector<unsigned char> jpeg);
  /// `depth_m` CV_32FC1, kept as given (the caller hands over its own buffer).
  void on_true_depth(std::int64_t t_ns, cv::Mat depth_m);
  /// A depth map of the keyframe at `keyframe_t_ns`, `inv_depth_per_m` row-major width x height,
  /// 0 where invalid. Composes an example when one is due and the keyframe's image and true depth
  /// are still held; returns whether it did.
  bool on_depth_map(std::int64_t keyframe_t_ns, int width, int height, const float* inv_depth_per_m);

  const std::vector<FlightFrame>& frames() const { return frames_; }
  /// All examples taken: the caller may stop handing it images.
  bool done() const { return frames_.size() >= options_.max_frames; }

 private:
  FlightFramesOptions options_;
  std::deque<std::pair<std::int64_t, std::vector<unsigned char>>> jpegs_;
  std::deque<std::pair<std::int64_t, cv::Mat>> true_depths_;
  std::int64_t first_depth_t_ns_ = -1;
  std::int64_t next_due_t_ns_ = 0;
  std::vector<FlightFrame> frames_;
};

}  // namespace mav::tools
