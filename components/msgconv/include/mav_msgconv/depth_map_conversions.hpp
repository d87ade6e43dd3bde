#pragma once
// The semi-dense depth map message (idl/mav_perception.idl DepthMap: parallel pixel_index,
// inv_depth_per_m and inv_depth_var sequences) to and from the dense image pair the VO keeps and
// the mapper, viewer and reports take. The VO's maps hold an estimate on ~20 % of the pixels;
// sending only those is what keeps the depth stream (and a recording of it) at a quarter of the
// bytes of a dense 640x480 float pair.
#include <optional>
#include <string>

#include <opencv2/core.hpp>

#include "mav_perception.h"

namespace mav::msgconv {

/// Fills m.pixel_index / inv_depth_per_m / inv_depth_var from a dense pair (CV_32FC1, same size,
/// row-major index v * cols + u) and sets m.width / m.height. A pixel is sent when its inverse
/// depth is finite and > 0 and its variance finite and > 0; anything else is "no estimate".
/// Throws std::invalid_argument on a type or size mismatch (a programming error, not input).
void set_depth_pixels(mav::msg::DepthMap& m, const cv::Mat& inv_depth_per_m, const cv::Mat& inv_depth_var);

/// Why the pixel part of a received map is malformed, or nothing: width/height within
/// 1..max_side_px, the three sequences of one length no longer than width * height, indices
/// strictly increasing and inside the image, every value finite and > 0.
std::optional<std::string> check_depth_pixels(const mav::msg::DepthMap& m, std::uint32_t max_side_px = 8192);

/// The dense pair (CV_32FC1, height x width, 0 where there is no estimate) of a map that
/// check_depth_pixels accepted.
struct DenseDepth {
  cv::Mat inv_depth_per_m;
  cv::Mat inv_depth_var;
};
DenseDepth to_dense_depth(const mav::msg::DepthMap& m);

}  // namespace mav::msgconv
