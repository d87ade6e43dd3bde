#include "mav_planner/library_plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "mav_files/atomic_file.hpp"

namespace mav::planner {

namespace {

/// Heading-frame metres -> pixels: x (forward) up, y (left) to the left.
struct View {
  double px_per_m = 1.0;
  double x_top_m = 0.0;   // x at the top row
  double y_left_m = 0.0;  // y at the left column
  cv::Point to_px(double x_m, double y_m) const {
    return {static_cast<int>(std::lround((y_left_m - y_m) * px_per_m)),
            static_cast<int>(std::lround((x_top_m - x_m) * px_per_m))};
  }
};

void draw(cv::Mat& img, const View& v, const LibraryTrajectory& t, const cv::Scalar& colour, int thickness) {
  std::vector<cv::Point> pts;
  pts.reserve(t.samples.size());
  for (const TrajectorySample& s : t.samples) pts.push_back(v.to_px(s.x_m, s.y_m));
  cv::polylines(img, pts, false, colour, thickness, cv::LINE_AA);
}

}  // namespace

void plot_library_png(const TrajectoryLibrary& lib, const std::string& png_path, const LibraryPlotOptions& o) {
  if (o.size_px < 100 || o.size_px > 8000) {
    throw std::invalid_argument("plot_library_png: size_px " + std::to_string(o.size_px) + " outside [100, 8000]");
  }
  if (!(o.margin_m >= 0.0 && o.margin_m <= 100.0)) throw std::invalid_argument("plot_library_png: margin_m outside [0, 100]");
  if (o.pick_thickness_px < 1 || o.pick_thickness_px > 20) {
    throw std::invalid_argument("plot_library_png: pick_thickness_px outside [1, 20]");
  }
  const std::vector<LibraryTrajectory> mother =
      o.show_mother_set ? build_mother_set(lib.options) : std::vector<LibraryTrajectory>{};

  // Extent of everything drawn, then a square view around it.
  double x_min = 0.0, x_max = 0.0, y_min = 0.0, y_max = 0.0;
  auto extend = [&](const std::vector<LibraryTrajectory>& set) {
    for (const auto& t : set) {
      for (const auto& s : t.samples) {
        x_min = std::min(x_min, s.x_m);
        x_max = std::max(x_max, s.x_m);
        y_min = std::min(y_min, s.y_m);
        y_max = std::max(y_max, s.y_m);
      }
    }
  };
  extend(mother);
  extend(lib.trajectories);
  const double span_m = std::max({x_max - x_min, y_max - y_min, 1.0}) + 2.0 * o.margin_m;
  View v;
  v.px_per_m = o.size_px / span_m;
  v.x_top_m = 0.5 * (x_min + x_max) + 0.5 * span_m;
  v.y_left_m = 0.5 * (y_min + y_max) + 0.5 * span_m;

  cv::Mat img(o.size_px, o.size_px, CV_8UC3, cv::Scalar(255, 255, 255));
  // Metre grid.
  const cv::Scalar grid(235, 235, 235), axis(150, 150, 150), text(60, 60, 60);
  for (int m = static_cast<int>(std::floor(v.x_top_m - span_m)); m <= static_cast<int>(std::ceil(v.x_top_m)); ++m) {
    const int row = v.to_px(m, 0).y;
    cv::line(img, {0, row}, {o.size_px - 1, row}, m == 0 ? axis : grid, 1);
  }
  for (int m = static_cast<int>(std::floor(v.y_left_m - span_m)); m <= static_cast<int>(std::ceil(v.y_left_m)); ++m) {
    const int col = v.to_px(0, m).x;
    cv::line(img, {col, 0}, {col, o.size_px - 1}, m == 0 ? axis : grid, 1);
  }
  for (const auto& t : mother) draw(img, v, t, cv::Scalar(205, 205, 205), 1);

  // Picks: hue by pick order (OpenCV hue range 0..179), drawn last-first so the first picks are on top.
  const int n = lib.size();
  for (int k = n - 1; k >= 0; --k) {
    cv::Mat hsv(1, 1, CV_8UC3, cv::Scalar(static_cast<int>(150.0 * k / std::max(1, n - 1)), 230, 210));
    cv::Mat bgr;
    cv::cvtColor(hsv, bgr, cv::COLOR_HSV2BGR);
    const cv::Vec3b c = bgr.at<cv::Vec3b>(0, 0);
    draw(img, v, lib.trajectories[k], cv::Scalar(c[0], c[1], c[2]), o.pick_thickness_px);
  }
  cv::circle(img, v.to_px(0, 0), 4, cv::Scalar(0, 0, 0), cv::FILLED, cv::LINE_AA);

  // Scale bar (1 m) and labels.
  const int bar_px = static_cast<int>(std::lround(v.px_per_m));
  const cv::Point bar0(20, o.size_px - 25), bar1(20 + bar_px, o.size_px - 25);
  cv::line(img, bar0, bar1, cv::Scalar(0, 0, 0), 3);
  cv::line(img, bar0 + cv::Point(0, -6), bar0 + cv::Point(0, 6), cv::Scalar(0, 0, 0), 2);
  cv::line(img, bar1 + cv::Point(0, -6), bar1 + cv::Point(0, 6), cv::Scalar(0, 0, 0), 2);
  cv::putText(img, "1 m", bar0 + cv::Point(0, -10), cv::FONT_HERSHEY_SIMPLEX, 0.5, text, 1, cv::LINE_AA);
  const std::string title = std::to_string(n) + " of " + std::to_string(lib.mother_size) +
                            " (max dispersion), grid 1 m, x forward (up), y left";
  cv::putText(img, title, {10, 22}, cv::FONT_HERSHEY_SIMPLEX, 0.5, text, 1, cv::LINE_AA);
  char kappa[96];
  std::snprintf(kappa, sizeof kappa, "kappa_max %.3f /m at %.2f m/s, min dispersion %.3f m", lib.kappa_max_per_m,
                lib.options.speed_mps, lib.min_pairwise_distance_m);
  cv::putText(img, kappa, {10, 44}, cv::FONT_HERSHEY_SIMPLEX, 0.5, text, 1, cv::LINE_AA);

  files::AtomicFileWriter file(png_path);  // a viewer never opens half a PNG
  bool ok = false;
  try {
    ok = cv::imwrite(file.tmp_path().string(), img);
  } catch (const cv::Exception& e) {
    throw std::runtime_error("plot_library_png: cannot write " + png_path + ": " + e.what());
  }
  if (!ok) throw std::runtime_error("plot_library_png: cannot write " + png_path);
  try {
    file.commit();
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(std::string("plot_library_png: ") + e.what());
  }
}

}  // namespace mav::planner
