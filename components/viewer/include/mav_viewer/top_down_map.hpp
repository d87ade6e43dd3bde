#pragma once
// The live page's top-down map of the flight: the path flown (estimated state and, in
// simulation, ground truth), the occupied voxels of the mapper's local window (the mean and the
// near hypothesis of Sec. IV-C), the planner's trajectory library placed where the chosen
// trajectory starts (Sec. V-A: 78 candidates), the chosen one over it, and the vehicle. World
// frame, x to the right and y up, centred on the vehicle so the view follows the flight.
#include <array>
#include <cstddef>
#include <deque>
#include <optional>
#include <vector>

#include <opencv2/core.hpp>

#include "mav_config/config.hpp"
#include "mav_planner/library.hpp"

namespace mav::viewer {

struct MapViewOptions {
  /// Width and height of the map image, px. [64, 2048].
  int size_px = 360;
  /// World distance across the image, m. [2, 1000].
  double span_m = 30.0;
  /// Grid spacing, m (0: no grid). [0, 100].
  double grid_m = 5.0;
  /// Points each flown path keeps (the oldest go first), so a long flight costs bounded memory. [2, 1e6].
  int max_path_points = 20000;
  /// A path grows only once the vehicle moved this far from its last point, m. [0, 10].
  double path_step_m = 0.05;

  /// Throws config::ConfigError naming the key and its allowed range.
  void validate() const;
  /// Keys as the fields; absent keys keep the defaults.
  static MapViewOptions from_config(const config::Node& node);
};

using PointXY = std::array<double, 2>;

/// A flown path of bounded length, thinned to one point per `step_m` of travel.
class FlightPath {
 public:
  FlightPath(std::size_t max_points, double step_m) : max_points_(max_points < 2 ? 2 : max_points), step_m_(step_m) {}
  /// Appends (x, y) unless it is closer than step_m to the last point; false when skipped.
  bool add(double x_m, double y_m);
  const std::deque<PointXY>& points() const { return points_; }

 private:
  std::size_t max_points_;
  double step_m_;
  std::deque<PointXY> points_;
};

/// The vehicle on the map: position and heading (yaw about world z, from +x towards +y).
struct MapVehicle {
  double x_m = 0.0;
  double y_m = 0.0;
  double yaw_rad = 0.0;
};

struct MapScene {
  std::optional<MapVehicle> vehicle;
  std::vector<PointXY> path_estimated;  ///< the state estimate's path
  std::vector<PointXY> path_truth;      ///< the simulator's ground truth, when present
  std::vector<PointXY> occupied_mean;   ///< occupied voxel centres (x, y) of the mean hypothesis
  std::vector<PointXY> occupied_near;   ///< ... of the near (-1 sigma) hypothesis
  std::vector<std::vector<PointXY>> library;  ///< the library placed at the chosen trajectory's start
  std::vector<PointXY> chosen;                ///< the chosen trajectory
};

/// Colours of the map (BGR), named so tests and the page's legend agree with the drawing.
struct MapColours {
  static constexpr std::array<unsigned char, 3> kBackground{28, 28, 28};
  static constexpr std::array<unsigned char, 3> kGrid{58, 58, 58};
  static constexpr std::array<unsigned char, 3> kOccupiedMean{200, 200, 200};
  static constexpr std::array<unsigned char, 3> kOccupiedNear{70, 70, 230};
  static constexpr std::array<unsigned char, 3> kLibrary{100, 100, 100};
  static constexpr std::array<unsigned char, 3> kChosen{255, 0, 255};
  static constexpr std::array<unsigned char, 3> kPathEstimated{255, 255, 0};
  static constexpr std::array<unsigned char, 3> kPathTruth{80, 200, 80};
  static constexpr std::array<unsigned char, 3> kVehicle{0, 255, 255};
};

/// BGR image (size_px x size_px) of the scene, centred on the vehicle (or the world origin
/// before any pose). Pixel (u, v) of world (x, y): u = size/2 + (x - cx) * s, v = size/2 - (y - cy) * s,
/// s = size_px / span_m.
cv::Mat render_top_down_map(const MapScene& scene, const MapViewOptions& options);

/// A trajectory library (heading frame: x forward, y left, start at the origin) placed in the
/// world at `start` with heading `heading_rad` and height `z_m`: one polyline per trajectory,
/// x, y, z in metres, p_w = start + R_z(heading) p_h (how the planner flies the library).
std::vector<std::vector<std::array<double, 3>>> place_library(const planner::TrajectoryLibrary& library,
                                                              const std::array<double, 3>& start_w_m,
                                                              double heading_rad);

}  // namespace mav::viewer
