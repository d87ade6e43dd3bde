#pragma once
// The estimated depth as people look at it: the direct VO's inverse-depth map (Sec. IV-B,
// semi-dense, 0 where a pixel has no estimate) in the paper's inverted jet (Fig. 3: near red,
// far blue, black where there is no depth), through the colour map of components/sensors.
#include <cstdint>
#include <span>
#include <vector>

#include <opencv2/core.hpp>

#include "mav_sensors/depth_colormap.hpp"

namespace mav::viewer {

/// BGR image (CV_8UC3, height x width) of a row-major inverse-depth map in 1/m: depth = 1 / inv;
/// invalid pixels (inv <= 0, NaN, inf) are black. Throws std::invalid_argument when the map's
/// size is not width * height (or either is 0).
cv::Mat inverse_depth_to_jet(std::span<const float> inv_depth_per_m, std::uint32_t width, std::uint32_t height,
                             const sensors::DepthColormapOptions& colours = {});

/// PNG bytes of a BGR image; `compression` 0-9 (zlib level: 1 is ~4x faster than the default 3
/// for a few percent more bytes, what a live view wants). Throws std::runtime_error if OpenCV fails.
std::vector<std::uint8_t> encode_png(const cv::Mat& bgr, int compression = 1);
/// JPEG bytes of a BGR image at `quality` 1-100.
std::vector<std::uint8_t> encode_jpeg(const cv::Mat& bgr, int quality = 80);

}  // namespace mav::viewer
