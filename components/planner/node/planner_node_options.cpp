#include "planner_node_options.hpp"

#include <cmath>
#include <filesystem>

namespace mav::planner {

PlannerNodeOptions PlannerNodeOptions::from_config(const config::Node& node, const std::string& source_dir) {
  PlannerNodeOptions o;
  if (!node.is_null()) {
    node.reject_unknown_keys({"planner", "library", "mode", "goal_w_m", "goal_tolerance_m", "height_w_m",
                              "max_map_age_s", "state_timeout_s", "heading_from_velocity_above_mps",
                              "replan_period_s", "max_map_travel_m", "max_last_map_age_s", "takeoff"});
    if (node.has("planner")) o.planner = PlannerOptions::from_config(node.child("planner"));
    o.library_file = node.get_string("library", o.library_file);
    o.mode = node.get_enum("mode", o.mode, {"multi", "single", "reactive", "oracle"});
    if (node.has("goal_w_m")) {
      const std::vector<double> g = node.get_double_list("goal_w_m", {}, 2);
      if (!std::isfinite(g[0]) || !std::isfinite(g[1])) node.fail("goal_w_m", "two finite numbers [x, y]");
      o.goal_w_m = Eigen::Vector2d(g[0], g[1]);
    }
    o.goal_tolerance_m = node.get_double("goal_tolerance_m", o.goal_tolerance_m, {0.1, 100.0});
    o.height_w_m = node.get_double("height_w_m", o.height_w_m, {0.3, 100.0});
    o.max_map_age_s = node.get_double("max_map_age_s", o.max_map_age_s, {0.01, 60.0});
    o.state_timeout_s = node.get_double("state_timeout_s", o.state_timeout_s, {0.01, 10.0});
    o.heading_from_velocity_above_mps =
        node.get_double("heading_from_velocity_above_mps", o.heading_from_velocity_above_mps, {0.0, 10.0});
    o.replan_period_s = node.get_double("replan_period_s", o.replan_period_s, {0.0, 10.0});
    o.max_map_travel_m = node.get_double("max_map_travel_m", o.max_map_travel_m, {0.0, 100.0});
    o.max_last_map_age_s = node.get_double("max_last_map_age_s", o.max_last_map_age_s, {0.0, 3600.0});
    if (node.has("takeoff")) {
      const config::Node t = node.child("takeoff");
      t.reject_unknown_keys({"start_speed_mps", "ramp_s"});
      o.takeoff.start_speed_mps = t.get_double("start_speed_mps", o.takeoff.start_speed_mps, {0.05, 10.0});
      o.takeoff.ramp_s = t.get_double("ramp_s", o.takeoff.ramp_s, {0.0, 600.0});
    }
  }
  o.set_mode(o.mode);
  if (std::filesystem::path(o.library_file).is_relative())
    o.library_file = (std::filesystem::path(source_dir) / o.library_file).lexically_normal().string();
  o.planner.validate();
  o.takeoff.validate();
  return o;
}

void PlannerNodeOptions::set_mode(const std::string& mode_name) {
  mode = mode_name;
  // single and reactive score the mean map alone (Fig. 9's baselines). The oracle is the flight
  // system with perfect depth: the three hypotheses, built by the mapper around the true depth
  // (truth_relative_depth_sigma), scored as multi scores the VO's — so the comparison with multi
  // isolates the depth, not the planner's rule (scoring its mean map alone, it had single's
  // margin: 5 interventions in 1050 m against multi's 0, docs/results.md).
  planner.hypotheses = mode == "multi" || mode == "oracle" ? HypothesisUse::kMulti : HypothesisUse::kSingle;
}

}  // namespace mav::planner
