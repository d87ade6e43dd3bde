#include "mav_world/top_down.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "mav_files/atomic_file.hpp"

namespace mav::world {

cv::Mat render_top_down(const Forest& forest, double pixels_per_m, const std::vector<Eigen::Vector2d>& path_world_m,
                        const std::vector<TopDownMark>& marks) {
  if (!(pixels_per_m > 0.0 && pixels_per_m <= 100.0)) {
    throw std::invalid_argument("render_top_down: pixels_per_m must lie in (0, 100]");
  }
  const ForestOptions& o = forest.options();
  const double width_px = std::ceil((o.x_max_m - o.x_min_m) * pixels_per_m);
  const double height_px = std::ceil((o.y_max_m - o.y_min_m) * pixels_per_m);
  if (width_px * height_px > 64.0e6) throw std::invalid_argument("render_top_down: image over 64 Mpixel");
  const int cols = std::max(1, static_cast<int>(width_px)), rows = std::max(1, static_cast<int>(height_px));
  const auto to_px = [&](const Eigen::Vector2d& p) {
    return cv::Point2d((p.x() - o.x_min_m) * pixels_per_m, (o.y_max_m - p.y()) * pixels_per_m);
  };
  // Fixed-point coordinates (4 fractional bits) keep sub-pixel positions of small discs.
  constexpr int kShift = 4;
  const auto fixed = [&](const cv::Point2d& p) { return cv::Point(cvRound(p.x * 16.0), cvRound(p.y * 16.0)); };

  cv::Mat image(rows, cols, CV_8UC3);
  const GroundModel& ground = forest.ground();
  const double amplitude = std::max(ground.amplitude_m(), 1e-9);
  for (int r = 0; r < rows; ++r) {
    auto* px = image.ptr<cv::Vec3b>(r);
    const double y = o.y_max_m - (r + 0.5) / pixels_per_m;
    for (int c = 0; c < cols; ++c) {
      const double x = o.x_min_m + (c + 0.5) / pixels_per_m;
      const double shade = ground.is_flat() ? 0.0 : ground.height_m(x, y) / amplitude;  // [-1, 1]
      px[c] = cv::Vec3b(cv::saturate_cast<uchar>(150 + 25 * shade), cv::saturate_cast<uchar>(190 + 25 * shade),
                        cv::saturate_cast<uchar>(170 + 25 * shade));
    }
  }
  if (o.clear_radius_m > 0.0) {
    cv::circle(image, fixed(to_px({o.start_x_m, o.start_y_m})), cvRound(o.clear_radius_m * pixels_per_m * 16.0),
               cv::Scalar(128, 128, 128), 1, cv::LINE_AA, kShift);
  }
  for (const Tree& t : forest.trees()) {
    const cv::Point2d base = to_px(t.base_xy_m);
    if (t.lean_rad > 0.0) {
      cv::line(image, fixed(base), fixed(to_px(t.top_world_m().head<2>())), cv::Scalar(70, 110, 90), 1, cv::LINE_AA,
               kShift);
    }
    const int radius = std::max(16, cvRound(t.radius_m * pixels_per_m * 16.0));
    cv::circle(image, fixed(base), radius, cv::Scalar(30, 55, 85), cv::FILLED, cv::LINE_AA, kShift);
  }
  if (path_world_m.size() >= 2) {
    std::vector<cv::Point> polyline;
    polyline.reserve(path_world_m.size());
    for (const Eigen::Vector2d& p : path_world_m) polyline.push_back(fixed(to_px(p)));
    cv::polylines(image, polyline, false, cv::Scalar(0, 0, 230), 2, cv::LINE_AA, kShift);
  }
  for (const TopDownMark& m : marks) {
    const cv::Point2d p = to_px(m.p_world_m);
    cv::circle(image, fixed(p), std::max(1, m.radius_px) * 16, m.color_bgr, cv::FILLED, cv::LINE_AA, kShift);
    if (!m.label.empty()) {
      cv::putText(image, m.label, cv::Point(cvRound(p.x) + m.radius_px + 2, cvRound(p.y) - m.radius_px),
                  cv::FONT_HERSHEY_SIMPLEX, 0.4, m.color_bgr, 1, cv::LINE_AA);
    }
  }
  return image;
}

void write_png(const std::string& path, const cv::Mat& image) {
  files::AtomicFileWriter file(path);  // a report page never shows half a picture
  bool ok = false;
  try {
    ok = cv::imwrite(file.tmp_path().string(), image);
  } catch (const cv::Exception& e) {
    throw std::runtime_error("cannot write PNG " + path + ": " + e.what());
  }
  if (!ok) throw std::runtime_error("cannot write PNG " + path);
  try {
    file.commit();
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(std::string("cannot write PNG ") + e.what());
  }
}

}  // namespace mav::world
