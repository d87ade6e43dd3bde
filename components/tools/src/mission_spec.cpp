#include "mission_spec.hpp"

#include <cmath>
#include <filesystem>

#include "mav_planner/library_io.hpp"

namespace mav::tools {

namespace {

std::string library_speed_limit(double design_mps, const std::string& library_path) {
  return "at most the planner library's design speed (" + config::format_number(design_mps) + " m/s, " + library_path +
         "); a faster mission names a library built for it (planner_library)";
}

}  // namespace

void MissionSpec::override_speed(double speed, const std::string& source, const std::string& key) {
  if (library_speed_mps > 0.0 && speed > library_speed_mps + 1e-9)
    throw config::ConfigError(source, key, library_speed_limit(library_speed_mps, library_path_) + " of mission " + file,
                              config::format_number(speed));
  speed_mps = speed;
}

MissionSpec MissionSpec::load(const std::string& path, const std::string& source_dir) {
  const config::Node n = config::Node::load_file(path);
  MissionSpec m;
  m.file = path;
  n.reject_unknown_keys({"world", "seed", "speed_mps", "goal_w_m", "distance_m", "time_limit_s", "mode", "wind",
                          "planner_library"});
  m.world_file = n.require_string("world");
  if (std::filesystem::path(m.world_file).is_relative())
    m.world_file = (std::filesystem::path(source_dir) / m.world_file).lexically_normal().string();
  // error_code forms of exists(): a path the file system refuses (too long, say) is "no such
  // file", not a filesystem_error out of the loader (found by fuzz_mission).
  std::error_code ec;
  if (!std::filesystem::exists(m.world_file, ec)) n.fail("world", "an existing world file", m.world_file);
  if (n.has("seed")) m.seed = static_cast<int>(n.require_int("seed", {0, 1e9}));
  m.speed_mps = n.get_double("speed_mps", m.speed_mps, {0.2, 3.0});
  // The library's turns are as tight as its design speed allows (bank and yaw-rate limits):
  // flown faster they would ask for more bank than the airframe may use.
  const std::string library_key = n.get_string("planner_library", "");
  const std::string library = library_key.empty() ? std::string("config/planner/library.txt") : library_key;
  const std::string library_path = std::filesystem::path(library).is_relative()
                                       ? (std::filesystem::path(source_dir) / library).lexically_normal().string()
                                       : library;
  if (!library_key.empty()) {
    if (!std::filesystem::exists(library_path, ec)) n.fail("planner_library", "an existing library file", library_path);
    m.planner_library = library_path;
  }
  if (std::filesystem::exists(library_path, ec)) {
    m.library_speed_mps = planner::load_library(library_path).options.speed_mps;
    if (m.speed_mps > m.library_speed_mps + 1e-9)
      n.fail("speed_mps", library_speed_limit(m.library_speed_mps, library_path), config::format_number(m.speed_mps));
  }
  m.library_path_ = library_path;
  if (n.has("goal_w_m")) {
    const std::vector<double> g = n.get_double_list("goal_w_m", {}, 2);
    if (!std::isfinite(g[0]) || !std::isfinite(g[1])) n.fail("goal_w_m", "two finite numbers [x, y]");
    m.goal_w_m = Eigen::Vector2d(g[0], g[1]);
  }
  m.distance_m = n.get_double("distance_m", m.distance_m, {1.0, 1e6});
  m.time_limit_s = n.get_double("time_limit_s", m.time_limit_s, {0.0, 1e6});
  m.mode = n.get_enum("mode", m.mode, {"multi", "single", "reactive", "oracle"});
  m.wind = n.get_bool("wind", m.wind);
  return m;
}

}  // namespace mav::tools
