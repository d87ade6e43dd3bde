#include "flight_frames.hpp"

#include <algorithm>
#include <cmath>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "mav_evaluation/percentiles.hpp"
#include "mav_sensors/depth_colormap.hpp"

namespace mav::tools {

namespace {

template <typename T>
void keep_last(std::deque<std::pair<std::int64_t, T>>& q, std::size_t n) {
  while (q.size() > n) q.pop_front();
}

template <typename T>
const T* find_stamp(const std::deque<std::pair<std::int64_t, T>>& q, std::int64_t t_ns) {
  for (const auto& [t, v] : q) {
    if (t == t_ns) return &v;
  }
  return nullptr;
}

void label(cv::Mat& panel, const std::string& text) {
  cv::rectangle(panel, cv::Rect(0, 0, panel.cols, 22), cv::Scalar(0, 0, 0), cv::FILLED);
  cv::putText(panel, text, cv::Point(6, 16), cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
}

}  // namespace

bool FlightFrames::wants(std::int64_t t_ns) const {
  if (done()) return false;
  if (first_depth_t_ns_ < 0) return true;  // the first due time is not known yet
  // 15 Hz frames: history frames span history / 15 s before the due time.
  const auto span_ns = static_cast<std::int64_t>(1e9 * static_cast<double>(options_.history) / 15.0);
  return t_ns >= next_due_t_ns_ - span_ns;
}

void FlightFrames::on_jpeg(std::int64_t t_ns, std::vector<unsigned char> jpeg) {
  if (frames_.size() >= options_.max_frames) return;
  jpegs_.emplace_back(t_ns, std::move(jpeg));
  keep_last(jpegs_, options_.history);
}

void FlightFrames::on_true_depth(std::int64_t t_ns, cv::Mat depth_m) {
  if (frames_.size() >= options_.max_frames || depth_m.type() != CV_32FC1) return;
  true_depths_.emplace_back(t_ns, std::move(depth_m));
  keep_last(true_depths_, options_.history);
}

bool FlightFrames::on_depth_map(std::int64_t keyframe_t_ns, int width, int height, const float* inv_depth_per_m) {
  if (frames_.size() >= options_.max_frames || width <= 0 || height <= 0) return false;
  if (first_depth_t_ns_ < 0) {
    first_depth_t_ns_ = keyframe_t_ns;
    next_due_t_ns_ = keyframe_t_ns + static_cast<std::int64_t>(options_.first_s * 1e9);
  }
  if (keyframe_t_ns < next_due_t_ns_) return false;
  const std::vector<unsigned char>* jpeg = find_stamp(jpegs_, keyframe_t_ns);
  const cv::Mat* truth = find_stamp(true_depths_, keyframe_t_ns);
  if (!jpeg || !truth) return false;  // no longer held: try the next map
  cv::Mat image = cv::imdecode(*jpeg, cv::IMREAD_COLOR);
  if (image.empty()) return false;
  // A depth map at another resolution than the camera's (a downsampled VO) is compared on its grid.
  const cv::Size grid(width, height);
  if (image.size() != grid) cv::resize(image, image, grid, 0, 0, cv::INTER_AREA);
  cv::Mat truth_on_grid = *truth;
  if (truth_on_grid.size() != grid) cv::resize(*truth, truth_on_grid, grid, 0, 0, cv::INTER_NEAREST);

  cv::Mat estimate_m(height, width, CV_32FC1);
  std::vector<double> abs_rel;
  for (int r = 0; r < height; ++r) {
    for (int c = 0; c < width; ++c) {
      const float inv = inv_depth_per_m[static_cast<std::size_t>(r) * width + c];
      const float d = inv > 0.0f && std::isfinite(inv) ? 1.0f / inv : 0.0f;
      estimate_m.at<float>(r, c) = d;
      const float t = truth_on_grid.at<float>(r, c);
      if (d > 0.0f && std::isfinite(t) && t > 0.0f) abs_rel.push_back(std::abs(d - t) / t);
    }
  }
  sensors::DepthColormapOptions jet;
  jet.far_m = options_.far_m;
  cv::Mat panels[3] = {image, sensors::depth_to_inverted_jet(estimate_m, jet), sensors::depth_to_inverted_jet(truth_on_grid, jet)};
  const char* names[3] = {"camera", "estimated depth (direct VO)", "true depth"};
  for (int i = 0; i < 3; ++i) {
    cv::resize(panels[i], panels[i], cv::Size(width / 2, height / 2), 0, 0, cv::INTER_AREA);
    label(panels[i], names[i]);
  }
  FlightFrame f;
  f.t_ns = keyframe_t_ns;
  cv::hconcat(panels, 3, f.composite_bgr);
  f.valid_pixels = abs_rel.size();
  f.median_abs_rel_error = abs_rel.empty() ? 0.0 : evaluation::median(abs_rel);
  frames_.push_back(std::move(f));
  next_due_t_ns_ = keyframe_t_ns + static_cast<std::int64_t>(options_.interval_s * 1e9);
  if (frames_.size() >= options_.max_frames) {  // nothing more to keep
    jpegs_.clear();
    true_depths_.clear();
  }
  return true;
}

}  // namespace mav::tools
