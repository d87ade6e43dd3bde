#pragma once
// A mission file (config/missions/*.yaml): where and how the whole system flies for `mav fly
// --mission` (seed Sec. VI-C). The harness turns it into the configs and the deploy file of one
// flight (mission_files.cpp) and watches the flight (mission_flight.cpp).
#include <optional>
#include <string>

#include <Eigen/Core>

#include "mav_config/config.hpp"

namespace mav::tools {

struct MissionSpec {
  std::string file;                       ///< where it came from (for messages)
  std::string world_file;                 ///< required: a world YAML (config/world/forest_*.yaml)
  std::optional<int> seed;                ///< replaces the world's and the wind's seeds
  double speed_mps = 1.5;                 ///< commanded speed (seed Sec. VI: 1.5 m/s)
  Eigen::Vector2d goal_w_m{420.0, 0.0};   ///< beyond the forest, so the vehicle must cross it
  double distance_m = 100.0;              ///< the flight ends after this autonomous distance
  double time_limit_s = 0.0;              ///< 0: 3 x distance / speed + 30 s
  std::string mode = "multi";             ///< multi | single | reactive | oracle (Fig. 9)
  bool wind = true;                       ///< false: calm air (the sim config's wind removed)
  /// The planner's trajectory library; empty: config/planner/planner.yaml's (built for
  /// 1.5 m/s). A faster mission names a library built for its speed (its curvature limit).
  std::string planner_library;
  /// The design speed of the library the planner flies (0: its file was not there to read).
  double library_speed_mps = 0.0;
  /// Replaces speed_mps by a speed given elsewhere (`source` and `key` name it: "command line"
  /// and "--speed", or a campaign file and its key); throws config::ConfigError naming them when
  /// it exceeds the library's design speed.
  void override_speed(double speed_mps, const std::string& source, const std::string& key);

  double effective_time_limit_s() const {
    return time_limit_s > 0.0 ? time_limit_s : 3.0 * distance_m / speed_mps + 30.0;
  }
  /// Keys world (required), seed, speed_mps, goal_w_m, distance_m, time_limit_s, mode, wind,
  /// planner_library; unknown keys refused; relative paths from source_dir; a speed above the
  /// library's design speed refused.
  static MissionSpec load(const std::string& path, const std::string& source_dir);

 private:
  std::string library_path_;  ///< the library library_speed_mps came from (for messages)
};

}  // namespace mav::tools
