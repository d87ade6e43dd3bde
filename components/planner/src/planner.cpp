#include "mav_planner/planner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace mav::planner {

namespace {

constexpr const char* kOptionsName = "planner::PlannerOptions";

double wrap_angle_rad(double a) {
  a = std::remainder(a, 2.0 * std::numbers::pi);
  return a <= -std::numbers::pi ? a + 2.0 * std::numbers::pi : a;
}

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

std::string num(double v) { return config::format_number(v); }

void check_request(const TrajectoryLibrary& lib, const PlanRequest& r, const std::vector<CollisionGrid>& grids,
                   int used, const PlannerOptions& o) {
  if (lib.trajectories.empty()) throw std::invalid_argument("planner: the library is empty");
  if (lib.distance_m.size() != lib.trajectories.size() * lib.trajectories.size()) {
    throw std::invalid_argument("planner: the library's derived data is stale (call update_derived())");
  }
  if (grids.empty() || grids.size() > kMaxHypotheses) {
    throw std::invalid_argument("planner: " + std::to_string(grids.size()) + " maps given, expected 1 to 3 (mean, near, far)");
  }
  if (!r.pos_w_m.allFinite() || !std::isfinite(r.heading_rad) || !r.goal_w_m.allFinite()) {
    throw std::invalid_argument("planner: the request's position, heading or goal is not finite");
  }
  if (r.previous_index < -1 || r.previous_index >= lib.size()) {
    throw std::invalid_argument("planner: previous_index " + std::to_string(r.previous_index) + " outside [-1, " +
                                std::to_string(lib.size() - 1) + "]");
  }
  if (o.speed_mps > lib.options.speed_mps * (1.0 + 1e-9)) {
    throw std::invalid_argument("planner: speed_mps " + num(o.speed_mps) + " above the library's design speed " +
                                num(lib.options.speed_mps) + " m/s (its curvatures are only feasible up to it)");
  }
  for (int h = 0; h < used; ++h) {
    const CollisionGrid& g = grids[h];
    const Eigen::Vector2d off = (r.pos_w_m.head<2>() - g.centre_xy_w_m()).cwiseAbs();
    if (off.maxCoeff() + lib.max_reach_m > g.half_extent_m() + 1e-9) {
      throw std::invalid_argument(std::string("planner: the ") + hypothesis_name(h) + " map's grid (half extent " +
                                  num(g.half_extent_m()) + " m, centre offset " + num(off.maxCoeff()) +
                                  " m) does not cover the library's reach " + num(lib.max_reach_m) + " m");
    }
    if (std::abs(g.height_w_m() - r.pos_w_m.z()) > 1e-6) {
      throw std::invalid_argument(std::string("planner: the ") + hypothesis_name(h) + " map's grid is at height " +
                                  num(g.height_w_m()) + " m, the vehicle at " + num(r.pos_w_m.z()) + " m");
    }
    if (g.cap_m() < o.vehicle_radius_m + o.safety_margin_m - 1e-12) {
      throw std::invalid_argument(std::string("planner: the ") + hypothesis_name(h) + " map's clearance cap " +
                                  num(g.cap_m()) + " m is below vehicle radius + safety margin");
    }
  }
}

}  // namespace

const char* hypothesis_name(int h) {
  switch (h) {
    case kMeanHypothesis: return "mean";
    case kNearHypothesis: return "near";
    case kFarHypothesis: return "far";
    default: return "unknown";
  }
}

std::string to_string(HypothesisUse use) { return use == HypothesisUse::kMulti ? "multi" : "single"; }

void PlannerOptions::validate() const {
  config::check_in_range(kOptionsName, "vehicle_radius_m", vehicle_radius_m, {0.0, 5.0}, true);
  config::check_in_range(kOptionsName, "safety_margin_m", safety_margin_m, {0.0, 5.0});
  config::check_in_range(kOptionsName, "collision_horizon_m", collision_horizon_m, {0.0, 100.0}, true);
  config::check_in_range(kOptionsName, "weight_proximity", weight_proximity, {0.0, 1e6});
  config::check_in_range(kOptionsName, "weight_goal_per_m", weight_goal_per_m, {0.0, 1e6});
  config::check_in_range(kOptionsName, "weight_heading_per_rad", weight_heading_per_rad, {0.0, 1e6});
  config::check_in_range(kOptionsName, "weight_smoothness_per_m", weight_smoothness_per_m, {0.0, 1e6});
  config::check_in_range(kOptionsName, "max_collision_probability", max_collision_probability, {0.0, 1.0});
  config::check_in_range(kOptionsName, "speed_mps", speed_mps, {0.0, 20.0}, true);
  config::check_in_range(kOptionsName, "field_of_view_half_rad", field_of_view_half_rad, {0.0, 3.15});
  config::check_in_range(kOptionsName, "seen_radius_m", seen_radius_m, {0.0, 100.0});
  config::check_in_range(kOptionsName, "weight_collision", weight_collision, {0.0, 1e6});
  grid.validate();
  if (grid.clearance_cap_m < vehicle_radius_m + safety_margin_m) {
    throw config::ConfigError(kOptionsName, "grid.clearance_cap_m",
                              "at least vehicle_radius_m + safety_margin_m = " + num(vehicle_radius_m + safety_margin_m),
                              num(grid.clearance_cap_m));
  }
}

PlannerOptions PlannerOptions::from_config(const config::Node& n) {
  PlannerOptions o;
  if (n.is_null()) return o;
  n.reject_unknown_keys({"vehicle_radius_m", "safety_margin_m", "collision_horizon_m", "weight_proximity",
                         "weight_goal_per_m", "weight_heading_per_rad", "weight_smoothness_per_m",
                         "max_collision_probability", "hypotheses", "speed_mps", "grid", "field_of_view_half_rad",
                         "seen_radius_m", "weight_collision"});
  o.vehicle_radius_m = n.get_double("vehicle_radius_m", o.vehicle_radius_m, {1e-6, 5.0});
  o.safety_margin_m = n.get_double("safety_margin_m", o.safety_margin_m, {0.0, 5.0});
  o.collision_horizon_m = n.get_double("collision_horizon_m", o.collision_horizon_m, {1e-6, 100.0});
  o.weight_proximity = n.get_double("weight_proximity", o.weight_proximity, {0.0, 1e6});
  o.weight_goal_per_m = n.get_double("weight_goal_per_m", o.weight_goal_per_m, {0.0, 1e6});
  o.weight_heading_per_rad = n.get_double("weight_heading_per_rad", o.weight_heading_per_rad, {0.0, 1e6});
  o.weight_smoothness_per_m = n.get_double("weight_smoothness_per_m", o.weight_smoothness_per_m, {0.0, 1e6});
  o.max_collision_probability = n.get_double("max_collision_probability", o.max_collision_probability, {0.0, 1.0});
  o.hypotheses = n.get_enum("hypotheses", "multi", {"multi", "single"}) == "multi" ? HypothesisUse::kMulti
                                                                                   : HypothesisUse::kSingle;
  o.speed_mps = n.get_double("speed_mps", o.speed_mps, {1e-6, 20.0});
  o.field_of_view_half_rad = n.get_double("field_of_view_half_rad", o.field_of_view_half_rad, {0.0, 3.15});
  o.seen_radius_m = n.get_double("seen_radius_m", o.seen_radius_m, {0.0, 100.0});
  o.weight_collision = n.get_double("weight_collision", o.weight_collision, {0.0, 1e6});
  o.grid = CollisionGridOptions::from_config(n.child("grid", false));
  o.validate();
  return o;
}

PlanResult plan(const TrajectoryLibrary& lib, const PlanRequest& req, const std::vector<CollisionGrid>& grids,
                const PlannerOptions& o) {
  o.validate();
  const int used = o.hypotheses == HypothesisUse::kSingle ? 1 : static_cast<int>(std::min<std::size_t>(grids.size(), kMaxHypotheses));
  check_request(lib, req, grids, used, o);
  const auto t0 = std::chrono::steady_clock::now();

  const int n = lib.size();
  PlanResult res;
  res.hypotheses_used = used;
  res.collision_probability.assign(n, 0.0);
  res.collides.assign(n, {false, false, false});
  res.min_clearance_m.assign(n, {0.0f, 0.0f, 0.0f});
  res.costs.assign(n, {});

  const double c = std::cos(req.heading_rad), s = std::sin(req.heading_rad);
  const double radius = o.vehicle_radius_m, band = o.vehicle_radius_m + o.safety_margin_m;
  const Eigen::Vector2d p0 = req.pos_w_m.head<2>(), goal = req.goal_w_m.head<2>();
  std::vector<Eigen::Vector2d> xy_w;
  std::vector<int> collide_count(n, 0);
  const double view_yaw = std::isfinite(req.view_yaw_rad) ? req.view_yaw_rad : req.heading_rad;

  for (int j = 0; j < n; ++j) {
    const LibraryTrajectory& t = lib.trajectories[j];
    xy_w.clear();
    bool unseen = false;
    for (const TrajectorySample& q : t.samples) {
      if (q.s_m > 0.0 && q.s_m <= o.collision_horizon_m + 1e-9) {
        xy_w.emplace_back(p0.x() + c * q.x_m - s * q.y_m, p0.y() + s * q.x_m + c * q.y_m);
        if (o.field_of_view_half_rad > 0.0 && std::hypot(q.x_m, q.y_m) > o.seen_radius_m) {
          const double bearing = req.heading_rad + std::atan2(q.y_m, q.x_m) - view_yaw;
          unseen = unseen || std::abs(wrap_angle_rad(bearing)) > o.field_of_view_half_rad;
        }
      }
    }
    double proximity = 0.0;
    for (int h = 0; h < used; ++h) {
      const CollisionGrid& g = grids[h];
      float min_c = static_cast<float>(g.cap_m());
      double intrusion = 0.0;
      for (const Eigen::Vector2d& p : xy_w) {
        const float cl = g.clearance_m(p.x(), p.y());
        min_c = std::min(min_c, cl);
        if (o.safety_margin_m > 0.0) intrusion += std::clamp((band - cl) / o.safety_margin_m, 0.0, 1.0);
      }
      const bool hit = min_c < radius;
      res.collides[j][h] = hit;
      res.min_clearance_m[j][h] = min_c;
      collide_count[j] += hit ? 1 : 0;
      if (!xy_w.empty()) proximity += intrusion / static_cast<double>(xy_w.size());
    }
    if (unseen) {  // not known to be free in any hypothesis
      collide_count[j] = used;
      for (int h = 0; h < used; ++h) res.collides[j][h] = true;
    }
    res.collision_probability[j] = static_cast<double>(collide_count[j]) / used;

    const TrajectorySample& end = t.samples.back();
    const Eigen::Vector2d end_w(p0.x() + c * end.x_m - s * end.y_m, p0.y() + s * end.x_m + c * end.y_m);
    const Eigen::Vector2d to_goal = goal - end_w;
    CostTerms& cost = res.costs[j];
    cost.proximity = o.weight_proximity * proximity / used;
    cost.goal = o.weight_goal_per_m * to_goal.norm();
    // At the goal the bearing is undefined: no heading cost within a millimetre of it.
    cost.heading = to_goal.norm() > 1e-3
                       ? o.weight_heading_per_rad *
                             std::abs(wrap_angle_rad(req.heading_rad + end.yaw_rad - std::atan2(to_goal.y(), to_goal.x())))
                       : 0.0;
    cost.smoothness = req.previous_index >= 0 ? o.weight_smoothness_per_m * lib.distance(j, req.previous_index) : 0.0;
  }

  // Lowest collision count (the probability's numerator, compared exactly), then lowest cost,
  // then lowest index.
  int best = 0;
  for (int j = 1; j < n; ++j) {
    if (collide_count[j] < collide_count[best] ||
        (collide_count[j] == collide_count[best] && res.costs[j].total() < res.costs[best].total())) {
      best = j;
    }
  }
  if (o.weight_collision > 0.0 && res.collision_probability[best] <= o.max_collision_probability + 1e-12) {
    // Among the flyable ones, collision probability as a (heavy) cost rather than a ranking.
    const auto score = [&](int j) { return o.weight_collision * res.collision_probability[j] + res.costs[j].total(); };
    for (int j = 0; j < n; ++j) {
      if (res.collision_probability[j] <= o.max_collision_probability + 1e-12 && score(j) < score(best)) best = j;
    }
  }
  res.safe = res.collision_probability[best] <= o.max_collision_probability + 1e-12;
  if (res.safe) {
    res.library_index = best;
    res.mother_index = lib.trajectories[best].mother_index;
    const LibraryTrajectory& t = lib.trajectories[best];
    res.trajectory.reserve(t.samples.size());
    for (const TrajectorySample& q : t.samples) {
      PlannedPoint pt;
      pt.t_from_start_s = q.s_m / o.speed_mps;
      pt.pos_w_m = Eigen::Vector3d(p0.x() + c * q.x_m - s * q.y_m, p0.y() + s * q.x_m + c * q.y_m, req.pos_w_m.z());
      const double yaw = req.heading_rad + q.yaw_rad;
      pt.yaw_rad = wrap_angle_rad(yaw);
      pt.vel_w_mps = Eigen::Vector3d(o.speed_mps * std::cos(yaw), o.speed_mps * std::sin(yaw), 0.0);
      res.trajectory.push_back(pt);
    }
  }
  res.scoring_ms = ms_since(t0);
  return res;
}

PlanResult plan_from_points(const TrajectoryLibrary& lib, const PlanRequest& req,
                            const std::vector<std::vector<Eigen::Vector3f>>& occupied_w_m, double resolution_m,
                            const PlannerOptions& o) {
  o.validate();
  if (occupied_w_m.empty() || occupied_w_m.size() > kMaxHypotheses) {
    throw std::invalid_argument("planner: " + std::to_string(occupied_w_m.size()) +
                                " maps given, expected 1 to 3 (mean, near, far)");
  }
  if (!req.pos_w_m.allFinite()) throw std::invalid_argument("planner: the request's position is not finite");
  const std::size_t used = o.hypotheses == HypothesisUse::kSingle ? 1 : occupied_w_m.size();
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<CollisionGrid> grids;
  grids.reserve(used);
  for (std::size_t h = 0; h < used; ++h) grids.emplace_back(occupied_w_m[h], resolution_m, req.pos_w_m, o.grid);
  const double build_ms = ms_since(t0);
  PlanResult res = plan(lib, req, grids, o);
  res.grid_build_ms = build_ms;
  return res;
}

}  // namespace mav::planner
