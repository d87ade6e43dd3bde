#include "mission_spec.hpp"

#include <cmath>
#include <filesystem>

namespace mav::tools {

MissionSpec MissionSpec::load(const std::string& path, const std::string& source_dir) {
  const config::Node n = config::Node::load_file(path);
  MissionSpec m;
  m.file = path;
  n.reject_unknown_keys({"world", "seed", "speed_mps", "goal_w_m", "distance_m", "time_limit_s", "mode", "wind"});
  m.world_file = n.require_string("world");
  if (std::filesystem::path(m.world_file).is_relative())
    m.world_file = (std::filesystem::path(source_dir) / m.world_file).lexically_normal().string();
  if (!std::filesystem::exists(m.world_file)) n.fail("world", "an existing world file", m.world_file);
  if (n.has("seed")) m.seed = static_cast<int>(n.require_int("seed", {0, 1e9}));
  // The planner's library is built for 1.5 m/s (its curvature limit); faster needs a new library.
  m.speed_mps = n.get_double("speed_mps", m.speed_mps, {0.2, 3.0});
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
