#include "mav_viewer/depth_view.hpp"

#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <stdexcept>
#include <string>

namespace mav::viewer {

cv::Mat inverse_depth_to_jet(std::span<const float> inv_depth_per_m, std::uint32_t width, std::uint32_t height,
                             const sensors::DepthColormapOptions& colours) {
  if (width == 0 || height == 0 || inv_depth_per_m.size() != static_cast<std::size_t>(width) * height) {
    throw std::invalid_argument("depth map of " + std::to_string(inv_depth_per_m.size()) + " values is not " +
                                std::to_string(width) + " x " + std::to_string(height));
  }
  cv::Mat depth_m(static_cast<int>(height), static_cast<int>(width), CV_32FC1);
  const float* inv = inv_depth_per_m.data();
  for (int r = 0; r < depth_m.rows; ++r) {
    float* d = depth_m.ptr<float>(r);
    for (int c = 0; c < depth_m.cols; ++c, ++inv) {
      // 0 marks "no estimate": the colour map makes depths <= 0 black.
      d[c] = (std::isfinite(*inv) && *inv > 0.0f) ? 1.0f / *inv : 0.0f;
    }
  }
  return sensors::depth_to_inverted_jet(depth_m, colours);
}

std::vector<std::uint8_t> encode_png(const cv::Mat& bgr, int compression) {
  std::vector<std::uint8_t> out;
  // Run-length strategy: a semi-dense depth image is mostly black runs. On a synthetic 640 x 480
  // one (30 000 jet pixels) at level 1: 10 ms and 83 kB against 17 ms and 107 kB by default.
  if (!cv::imencode(".png", bgr, out,
                    {cv::IMWRITE_PNG_COMPRESSION, compression, cv::IMWRITE_PNG_STRATEGY, cv::IMWRITE_PNG_STRATEGY_RLE})) {
    throw std::runtime_error("PNG encoding failed");
  }
  return out;
}

std::vector<std::uint8_t> encode_jpeg(const cv::Mat& bgr, int quality) {
  std::vector<std::uint8_t> out;
  if (!cv::imencode(".jpg", bgr, out, {cv::IMWRITE_JPEG_QUALITY, quality})) {
    throw std::runtime_error("JPEG encoding failed");
  }
  return out;
}

}  // namespace mav::viewer
