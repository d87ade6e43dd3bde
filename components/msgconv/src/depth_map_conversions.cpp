#include "mav_msgconv/depth_map_conversions.hpp"

#include <cmath>
#include <stdexcept>

namespace mav::msgconv {

namespace {

bool positive_finite(float x) { return std::isfinite(x) && x > 0.0f; }

}  // namespace

void set_depth_pixels(mav::msg::DepthMap& m, const cv::Mat& inv, const cv::Mat& var) {
  if (inv.type() != CV_32FC1 || var.type() != CV_32FC1 || inv.size() != var.size())
    throw std::invalid_argument("set_depth_pixels: expected two CV_32FC1 maps of one size");
  m.width(static_cast<std::uint32_t>(inv.cols));
  m.height(static_cast<std::uint32_t>(inv.rows));
  std::vector<std::uint32_t>& index = m.pixel_index();
  std::vector<float>& inv_out = m.inv_depth_per_m();
  std::vector<float>& var_out = m.inv_depth_var();
  index.clear();
  inv_out.clear();
  var_out.clear();
  // One pass to size the sequences exactly (the message is serialised right after).
  std::size_t n = 0;
  for (int v = 0; v < inv.rows; ++v) {
    const float* a = inv.ptr<float>(v);
    const float* b = var.ptr<float>(v);
    for (int u = 0; u < inv.cols; ++u) n += positive_finite(a[u]) && positive_finite(b[u]);
  }
  index.reserve(n);
  inv_out.reserve(n);
  var_out.reserve(n);
  for (int v = 0; v < inv.rows; ++v) {
    const float* a = inv.ptr<float>(v);
    const float* b = var.ptr<float>(v);
    const std::uint32_t row = static_cast<std::uint32_t>(v) * static_cast<std::uint32_t>(inv.cols);
    for (int u = 0; u < inv.cols; ++u) {
      if (!positive_finite(a[u]) || !positive_finite(b[u])) continue;
      index.push_back(row + static_cast<std::uint32_t>(u));
      inv_out.push_back(a[u]);
      var_out.push_back(b[u]);
    }
  }
}

std::optional<std::string> check_depth_pixels(const mav::msg::DepthMap& m, std::uint32_t max_side_px) {
  if (m.width() == 0 || m.height() == 0 || m.width() > max_side_px || m.height() > max_side_px)
    return "depth map size " + std::to_string(m.width()) + "x" + std::to_string(m.height()) + " (allowed 1.." +
           std::to_string(max_side_px) + " per side)";
  const std::size_t pixels = static_cast<std::size_t>(m.width()) * m.height();
  const std::size_t n = m.pixel_index().size();
  if (m.inv_depth_per_m().size() != n || m.inv_depth_var().size() != n)
    return "depth map carries " + std::to_string(n) + " pixel indices, " + std::to_string(m.inv_depth_per_m().size()) +
           " inverse depths and " + std::to_string(m.inv_depth_var().size()) + " variances (expected one each)";
  if (n > pixels)
    return "depth map of " + std::to_string(m.width()) + "x" + std::to_string(m.height()) + " carries " +
           std::to_string(n) + " estimates";
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t k = m.pixel_index()[i];
    if (k >= pixels) return "depth map pixel index " + std::to_string(k) + " outside the " + std::to_string(pixels) + "-pixel image";
    if (i > 0 && k <= m.pixel_index()[i - 1])
      return "depth map pixel indices not strictly increasing at entry " + std::to_string(i);
    if (!positive_finite(m.inv_depth_per_m()[i]) || !positive_finite(m.inv_depth_var()[i]))
      return "depth map estimate " + std::to_string(i) + " not finite and positive";
  }
  return std::nullopt;
}

DenseDepth to_dense_depth(const mav::msg::DepthMap& m) {
  DenseDepth d;
  const int rows = static_cast<int>(m.height()), cols = static_cast<int>(m.width());
  d.inv_depth_per_m = cv::Mat(rows, cols, CV_32FC1, cv::Scalar(0.0f));
  d.inv_depth_var = cv::Mat(rows, cols, CV_32FC1, cv::Scalar(0.0f));
  float* inv = d.inv_depth_per_m.ptr<float>();
  float* var = d.inv_depth_var.ptr<float>();
  for (std::size_t i = 0; i < m.pixel_index().size(); ++i) {
    inv[m.pixel_index()[i]] = m.inv_depth_per_m()[i];
    var[m.pixel_index()[i]] = m.inv_depth_var()[i];
  }
  return d;
}

}  // namespace mav::msgconv
