#include "mav_viewer/top_down_map.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>
#include <string>

namespace mav::viewer {

namespace {

cv::Scalar colour(const std::array<unsigned char, 3>& c) { return cv::Scalar(c[0], c[1], c[2]); }

struct Projection {
  double cx_m, cy_m, scale_px_per_m, half_px;
  cv::Point2d to_px(double x_m, double y_m) const {
    return {half_px + (x_m - cx_m) * scale_px_per_m, half_px - (y_m - cy_m) * scale_px_per_m};
  }
};

// cv::line takes integer pixels; 4 fractional bits keep sub-pixel positions of short segments.
constexpr int kShift = 4;
cv::Point fixed(const cv::Point2d& p) { return {cvRound(p.x * (1 << kShift)), cvRound(p.y * (1 << kShift))}; }

template <class Points>
void polyline(cv::Mat& img, const Projection& proj, const Points& points, const cv::Scalar& c, int thickness) {
  for (std::size_t i = 1; i < points.size(); ++i) {
    // Anti-aliasing blends a 1 px line into the background: thin lines stay crisp, in their colour.
    cv::line(img, fixed(proj.to_px(points[i - 1][0], points[i - 1][1])), fixed(proj.to_px(points[i][0], points[i][1])),
             c, thickness, thickness > 1 ? cv::LINE_AA : cv::LINE_8, kShift);
  }
}

void voxels(cv::Mat& img, const Projection& proj, const std::vector<PointXY>& points, const cv::Scalar& c, int radius_px) {
  for (const PointXY& p : points) {
    const cv::Point2d q = proj.to_px(p[0], p[1]);
    if (q.x < -radius_px || q.y < -radius_px || q.x > img.cols + radius_px || q.y > img.rows + radius_px) continue;
    const cv::Point centre(cvRound(q.x), cvRound(q.y));
    cv::rectangle(img, centre - cv::Point(radius_px, radius_px), centre + cv::Point(radius_px, radius_px), c, cv::FILLED);
  }
}

}  // namespace

void MapViewOptions::validate() const {
  const char* owner = "viewer::MapViewOptions";
  config::check_in_range(owner, "size_px", size_px, {64, 2048});
  config::check_in_range(owner, "span_m", span_m, {2.0, 1000.0});
  config::check_in_range(owner, "grid_m", grid_m, {0.0, 100.0});
  config::check_in_range(owner, "max_path_points", max_path_points, {2, 1e6});
  config::check_in_range(owner, "path_step_m", path_step_m, {0.0, 10.0});
}

MapViewOptions MapViewOptions::from_config(const config::Node& node) {
  MapViewOptions o;
  node.reject_unknown_keys({"size_px", "span_m", "grid_m", "max_path_points", "path_step_m"});
  o.size_px = static_cast<int>(node.get_int("size_px", o.size_px, {64, 2048}));
  o.span_m = node.get_double("span_m", o.span_m, {2.0, 1000.0});
  o.grid_m = node.get_double("grid_m", o.grid_m, {0.0, 100.0});
  o.max_path_points = static_cast<int>(node.get_int("max_path_points", o.max_path_points, {2, 1e6}));
  o.path_step_m = node.get_double("path_step_m", o.path_step_m, {0.0, 10.0});
  o.validate();
  return o;
}

bool FlightPath::add(double x_m, double y_m) {
  if (!std::isfinite(x_m) || !std::isfinite(y_m)) return false;
  if (!points_.empty()) {
    const PointXY& last = points_.back();
    if (std::hypot(x_m - last[0], y_m - last[1]) < step_m_) return false;
  }
  points_.push_back({x_m, y_m});
  while (points_.size() > max_points_) points_.pop_front();
  return true;
}

cv::Mat render_top_down_map(const MapScene& scene, const MapViewOptions& options) {
  options.validate();
  const int n = options.size_px;
  cv::Mat img(n, n, CV_8UC3, colour(MapColours::kBackground));
  Projection proj{scene.vehicle ? scene.vehicle->x_m : 0.0, scene.vehicle ? scene.vehicle->y_m : 0.0, n / options.span_m,
                  n / 2.0};
  if (options.grid_m > 0.0) {
    const double half_m = options.span_m / 2.0;
    const double x0 = std::floor((proj.cx_m - half_m) / options.grid_m) * options.grid_m;
    const double y0 = std::floor((proj.cy_m - half_m) / options.grid_m) * options.grid_m;
    for (double x = x0; x <= proj.cx_m + half_m; x += options.grid_m) {
      const int u = cvRound(proj.to_px(x, 0.0).x);
      cv::line(img, {u, 0}, {u, n - 1}, colour(MapColours::kGrid), 1);
    }
    for (double y = y0; y <= proj.cy_m + half_m; y += options.grid_m) {
      const int v = cvRound(proj.to_px(0.0, y).y);
      cv::line(img, {0, v}, {n - 1, v}, colour(MapColours::kGrid), 1);
    }
  }
  // Back to front: the library fan under the paths, the obstacles over both (a trajectory through
  // an obstacle must show the obstacle), the chosen trajectory and the vehicle on top.
  for (const auto& t : scene.library) polyline(img, proj, t, colour(MapColours::kLibrary), 1);
  polyline(img, proj, scene.path_truth, colour(MapColours::kPathTruth), 1);
  polyline(img, proj, scene.path_estimated, colour(MapColours::kPathEstimated), 1);
  // A voxel (0.1-0.2 m) is a pixel or two at the default scale: drawn at least 5 px wide to be seen.
  const int voxel_px = std::max(2, cvRound(0.1 * proj.scale_px_per_m));
  voxels(img, proj, scene.occupied_mean, colour(MapColours::kOccupiedMean), voxel_px);
  voxels(img, proj, scene.occupied_near, colour(MapColours::kOccupiedNear), voxel_px - 1);
  polyline(img, proj, scene.chosen, colour(MapColours::kChosen), 2);
  if (scene.vehicle) {
    const cv::Point2d c = proj.to_px(scene.vehicle->x_m, scene.vehicle->y_m);
    const double len_m = 12.0 / proj.scale_px_per_m;
    const cv::Point2d h = proj.to_px(scene.vehicle->x_m + len_m * std::cos(scene.vehicle->yaw_rad),
                                     scene.vehicle->y_m + len_m * std::sin(scene.vehicle->yaw_rad));
    cv::circle(img, fixed(c), 4 << kShift, colour(MapColours::kVehicle), cv::FILLED, cv::LINE_AA, kShift);
    cv::line(img, fixed(c), fixed(h), colour(MapColours::kVehicle), 2, cv::LINE_AA, kShift);
  }
  if (options.grid_m > 0.0) {  // scale: one grid cell, bottom left
    const int len = cvRound(options.grid_m * proj.scale_px_per_m);
    if (len < n / 2) {
      cv::line(img, {8, n - 10}, {8 + len, n - 10}, colour(MapColours::kOccupiedMean), 1);
      char label[32];
      std::snprintf(label, sizeof label, "%g m", options.grid_m);
      cv::putText(img, label, {12 + len, n - 6}, cv::FONT_HERSHEY_SIMPLEX, 0.35, colour(MapColours::kOccupiedMean), 1,
                  cv::LINE_AA);
    }
  }
  return img;
}

std::vector<std::vector<std::array<double, 3>>> place_library(const planner::TrajectoryLibrary& library,
                                                              const std::array<double, 3>& start_w_m,
                                                              double heading_rad) {
  const double c = std::cos(heading_rad), s = std::sin(heading_rad);
  std::vector<std::vector<std::array<double, 3>>> out;
  out.reserve(library.trajectories.size());
  for (const planner::LibraryTrajectory& t : library.trajectories) {
    std::vector<std::array<double, 3>> line;
    line.reserve(t.samples.size());
    for (const planner::TrajectorySample& p : t.samples) {
      line.push_back({start_w_m[0] + c * p.x_m - s * p.y_m, start_w_m[1] + s * p.x_m + c * p.y_m, start_w_m[2]});
    }
    out.push_back(std::move(line));
  }
  return out;
}

}  // namespace mav::viewer
