// mav_planner: receding-horizon planning on the base station (seed Sec. V-A). At every obstacle
// map the mapper publishes (one per depth map), the 78 trajectories of the maximum-dispersion
// library are laid at the vehicle's current pose and scored against the three depth hypotheses;
// the one least likely to collide on average over them, then best for the goal, is published in
// the world frame (reliable, last value kept). With no safe trajectory the planner publishes a
// stop at the vehicle's position, so the controller brakes there at once, and reports DEGRADED.
#include <cmath>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>

#include <CLI/CLI.hpp>

#include "mav_mappingPubSubTypes.h"
#include "mav_planner/library_io.hpp"
#include "mav_planningPubSubTypes.h"
#include "mav_runtime/component.hpp"
#include "mav_runtime/paths.hpp"
#include "mav_runtime/pubsub.hpp"
#include "mav_runtime/validators.hpp"
#include "mav_statePubSubTypes.h"
#include "nav_msgsPubSubTypes.h"
#include "planner_node_options.hpp"

namespace mav::planner {

namespace {

std::int64_t seconds_to_ns(double s) { return static_cast<std::int64_t>(std::llround(s * 1e9)); }
double ns_to_seconds(std::int64_t ns) { return static_cast<double>(ns) * 1e-9; }

/// An obstacle map as the planner keeps it: the three hypotheses' occupied voxel centres.
struct MapInput {
  std::int64_t t_ns = 0;
  Eigen::Vector2d vehicle_xy_w_m = Eigen::Vector2d::Zero();  // where the vehicle was when it was made
  double resolution_m = 0.1;
  std::vector<std::vector<Eigen::Vector3f>> occupied;  // mean, near, far
};

struct StateSample {
  std::int64_t t_ns = 0;
  Eigen::Vector3d pos_w_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d vel_w_mps = Eigen::Vector3d::Zero();
  double yaw_rad = 0.0;
};

/// The library, or a one-line refusal naming the file (config error: exit 2 at start-up).
TrajectoryLibrary load_or_refuse(const std::string& file) {
  try {
    return load_library(file);
  } catch (const LibraryError& e) {
    throw config::ConfigError(file, "library", "a trajectory library written by `mav planner library --out FILE`",
                              e.what());
  }
}

PlannerNodeOptions with_mode(PlannerNodeOptions o, const std::string& mode_flag) {
  if (!mode_flag.empty()) o.set_mode(mode_flag);
  return o;
}

class PlannerComponent final : public runtime::Component {
 public:
  PlannerComponent(runtime::ComponentContext& ctx, const std::string& mode_flag)
      : ctx_(ctx),
        options_(with_mode(PlannerNodeOptions::from_config(ctx.config, runtime::source_dir()), mode_flag)),
        library_(load_or_refuse(options_.library_file)),
        plans_(ctx.counters.get("plans")),
        unsafe_(ctx.counters.get("plans.no_safe_trajectory")),
        stale_(ctx.counters.get("map.stale")),
        out_of_order_(ctx.counters.get("map.out_of_order")),
        mode_mismatch_(ctx.counters.get("map.mode_mismatch")),
        no_state_(ctx.counters.get("plans.no_fresh_state")),
        failed_(ctx.counters.get("plans.failed")),
        replans_(ctx.counters.get("plans.on_last_map")) {
    ctx_.log.info() << "library " << options_.library_file << ": " << library_.size() << " of "
                    << library_.mother_size << " trajectories, mode " << options_.mode << ", goal ("
                    << options_.goal_w_m.x() << ", " << options_.goal_w_m.y() << ") m";
  }

  void start() override {
    auto& p = ctx_.participant;
    trajectory_pub_ =
        runtime::make_publisher<msg::TrajectoryPubSubType>(p, ctx_.topic(runtime::Stream::kTrajectory), "command");
    path_pub_ = runtime::make_publisher<nav_msgs::msg::PathPubSubType>(p, ctx_.topic(runtime::Stream::kPlannedPath),
                                                                      "state");
    states_ = runtime::make_subscriber<msg::VehicleStatePubSubType>(
        p, ctx_.topic(runtime::Stream::kState), "state",
        [this](const msg::VehicleState& m, const runtime::ReceiveInfo&) {
          if (!m.valid()) return;
          std::lock_guard<std::mutex> lock(mutex_);
          if (state_ && m.header().t_ns() <= state_->t_ns) return;
          StateSample s;
          s.t_ns = m.header().t_ns();
          s.pos_w_m = Eigen::Vector3d(m.pos_w_m()[0], m.pos_w_m()[1], m.pos_w_m()[2]);
          s.vel_w_mps = Eigen::Vector3d(m.vel_w_mps()[0], m.vel_w_mps()[1], m.vel_w_mps()[2]);
          s.yaw_rad = m.yaw_rad();
          state_ = s;
        },
        [this](const msg::VehicleState& m) -> std::optional<std::string> {
          if (m.vehicle_id() != ctx_.vehicle_id) return "state of vehicle '" + m.vehicle_id() + "'";
          for (double v : m.pos_w_m())
            if (!std::isfinite(v)) return "non-finite position";
          for (double v : m.vel_w_mps())
            if (!std::isfinite(v)) return "non-finite velocity";
          if (!std::isfinite(m.yaw_rad())) return "non-finite yaw";
          // No more than 10 s ahead of the last: one state decades ahead, once taken, would make
          // every true one "old" (mav fly --garbage).
          return state_order_.check(m.header().t_ns());
        });
    maps_ = runtime::make_subscriber<msg::ObstacleMapPubSubType>(
        p, ctx_.topic(runtime::Stream::kObstacleMap), "bulk",
        [this](const msg::ObstacleMap& m, const runtime::ReceiveInfo&) { on_map(m); },
        [this](const msg::ObstacleMap& m) -> std::optional<std::string> {
          if (auto bad = check_map(m)) return bad;
          // A map decades ahead, taken, made every true map after it "out of order" (214 of a
          // garbage flight's): no more than 10 s ahead of the last.
          return map_order_.check(m.header().t_ns());
        });
    if (options_.replan_period_s > 0.0 && !ctx_.lockstep)
      replan_thread_ = std::jthread([this](std::stop_token stop) { replan_loop(stop); });
  }

  void on_lockstep_tick(std::int64_t t_ns) override {
    if (options_.replan_period_s > 0.0) replan_if_due(t_ns);
  }

  void stop() override {
    ctx_.clock.interrupt();
    replan_thread_ = {};
    maps_ = {};
    states_ = {};
  }

  runtime::Health health() const override {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!planned_once_) return {true, "no obstacle map planned on yet"};
    if (at_goal_) return {};
    if (!last_safe_) return {true, "no safe trajectory: stopping"};
    return {};
  }

 private:
  std::optional<std::string> check_map(const msg::ObstacleMap& m) const {
    if (m.vehicle_id() != ctx_.vehicle_id) return "obstacle map of vehicle '" + m.vehicle_id() + "'";
    if (!std::isfinite(m.resolution_m()) || m.resolution_m() <= 0.0 || m.resolution_m() > 10.0)
      return "resolution " + std::to_string(m.resolution_m()) + " m outside (0, 10]";
    std::size_t n = 0;
    for (std::uint32_t c : m.counts()) n += c;
    if (m.occupied_w_m().size() != 3 * n)
      return "counts say " + std::to_string(n) + " voxels, the array holds " + std::to_string(m.occupied_w_m().size()) +
             " floats (expected " + std::to_string(3 * n) + ")";
    for (float v : m.occupied_w_m())
      if (!std::isfinite(v)) return "non-finite voxel centre";
    return std::nullopt;
  }

  void on_map(const msg::ObstacleMap& m) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (last_map_t_ns_ && m.header().t_ns() <= *last_map_t_ns_) {
        ++out_of_order_;
        return;
      }
      if (state_ && state_->t_ns - m.header().t_ns() > seconds_to_ns(options_.max_map_age_s)) {
        ++stale_;
        return;
      }
      last_map_t_ns_ = m.header().t_ns();
    }
    const bool reactive = options_.mode == "reactive";
    if (m.memory() == reactive) {
      ++mode_mismatch_;
      std::uint64_t suppressed = 0;
      if (mismatch_log_.allow(&suppressed))
        ctx_.log.warn() << "mode " << options_.mode << " but the mapper's maps " << (m.memory() ? "remember" : "forget")
                        << " past depth maps: run the mapper with memory " << (reactive ? "false" : "true");
    }
    // Unpack the three hypotheses (mean, near, far) in order.
    auto map = std::make_shared<MapInput>();
    map->t_ns = m.header().t_ns();
    map->vehicle_xy_w_m = Eigen::Vector2d(m.vehicle_pos_w_m()[0], m.vehicle_pos_w_m()[1]);
    map->resolution_m = m.resolution_m();
    map->occupied.resize(3);
    std::size_t k = 0;
    for (int h = 0; h < 3; ++h) {
      const std::uint32_t n = m.counts()[static_cast<std::size_t>(h)];
      map->occupied[static_cast<std::size_t>(h)].reserve(n);
      for (std::uint32_t i = 0; i < n; ++i, k += 3)
        map->occupied[static_cast<std::size_t>(h)].emplace_back(m.occupied_w_m()[k], m.occupied_w_m()[k + 1],
                                                                m.occupied_w_m()[k + 2]);
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      last_map_ = map;
    }
    plan(*map);
  }

  /// Plans again on the last map when none came for replan_period_s, while the vehicle is
  /// still near where the map was made (max_map_travel_m) and the map not too old.
  void replan_if_due(std::int64_t now_ns) {
    std::shared_ptr<const MapInput> map;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!last_map_ || !state_ || now_ns - last_plan_t_ns_ < seconds_to_ns(options_.replan_period_s)) return;
      const double travelled_m = (state_->pos_w_m.head<2>() - last_map_->vehicle_xy_w_m).norm();
      if (travelled_m > options_.max_map_travel_m ||
          state_->t_ns - last_map_->t_ns > seconds_to_ns(options_.max_last_map_age_s))
        return;  // flying blind: no plan, the controller brakes on its trajectory timeout
      map = last_map_;
    }
    ++replans_;
    plan(*map);
  }

  void replan_loop(std::stop_token stop) {
    const std::int64_t period = std::max<std::int64_t>(1'000'000, seconds_to_ns(options_.replan_period_s) / 4);
    std::int64_t next = ctx_.clock.now_ns();
    while (!stop.stop_requested()) {
      next += period;
      if (!ctx_.clock.sleep_until_ns(next)) break;
      if (stop.stop_requested()) break;
      replan_if_due(ctx_.clock.now_ns());
    }
  }

  void plan(const MapInput& map) {
    std::lock_guard<std::mutex> planning(planning_mutex_);
    std::optional<StateSample> state;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      state = state_;
    }
    const std::int64_t now_ns = ctx_.clock.now_ns();
    {
      std::lock_guard<std::mutex> lock(mutex_);
      last_plan_t_ns_ = now_ns;
    }
    if (!state || now_ns - state->t_ns > seconds_to_ns(options_.state_timeout_s)) {
      ++no_state_;
      return;  // no plan: the controller's own timeout brakes the vehicle
    }
    const std::vector<std::vector<Eigen::Vector3f>>& occupied = map.occupied;
    PlanRequest req;
    req.pos_w_m = Eigen::Vector3d(state->pos_w_m.x(), state->pos_w_m.y(), options_.height_w_m);
    const double speed = state->vel_w_mps.head<2>().norm();
    req.heading_rad = speed > options_.heading_from_velocity_above_mps
                          ? std::atan2(state->vel_w_mps.y(), state->vel_w_mps.x())
                          : state->yaw_rad;
    req.goal_w_m = Eigen::Vector3d(options_.goal_w_m.x(), options_.goal_w_m.y(), options_.height_w_m);
    req.previous_index = previous_index_;
    req.view_yaw_rad = state->yaw_rad;  // the camera looks along the body's heading

    const std::int64_t now = ctx_.clock.now_ns();
    msg::Trajectory t;
    t.vehicle_id(ctx_.vehicle_id);
    t.header().t_ns(std::max(now, last_trajectory_t_ns_ + 1));  // the controller refuses repeated stamps
    t.header().seq(seq_++);
    t.header().frame_id("world");
    t.start_t_ns(t.header().t_ns());
    t.perception_t_ns(map.t_ns);
    last_trajectory_t_ns_ = t.header().t_ns();

    const bool at_goal = (state->pos_w_m.head<2>() - options_.goal_w_m).norm() <= options_.goal_tolerance_m;
    bool safe = false;
    if (!at_goal) {
      // The first seconds slowly: the VO's first depth maps are nearly empty (take-off ramp).
      if (!first_plan_state_t_ns_) first_plan_state_t_ns_ = state->t_ns;
      PlannerOptions scoring = options_.planner;
      scoring.speed_mps = takeoff_speed_mps(options_.takeoff, options_.planner.speed_mps,
                                            ns_to_seconds(state->t_ns - *first_plan_state_t_ns_));
      PlanResult r;
      try {
        r = plan_from_points(library_, req, occupied, map.resolution_m, scoring);
      } catch (const std::exception& e) {
        ++failed_;
        std::uint64_t suppressed = 0;
        if (fail_log_.allow(&suppressed)) ctx_.log.error() << "planning failed: " << e.what();
        return;
      }
      safe = r.safe;
      if (!r.safe) log_unsafe(r, req, occupied);
      previous_index_ = r.safe ? r.library_index : -1;
      t.library_index(r.library_index);
      if (r.safe) {
        t.collision_cost(static_cast<float>(r.collision_probability[static_cast<std::size_t>(r.library_index)]));
        t.goal_cost(static_cast<float>(r.costs[static_cast<std::size_t>(r.library_index)].goal));
        for (const PlannedPoint& q : r.trajectory) {
          msg::TrajectoryPoint p;
          p.t_from_start_s(q.t_from_start_s);
          p.pos_w_m({q.pos_w_m.x(), q.pos_w_m.y(), q.pos_w_m.z()});
          p.vel_w_mps({q.vel_w_mps.x(), q.vel_w_mps.y(), q.vel_w_mps.z()});
          p.yaw_rad(q.yaw_rad);
          t.points().push_back(p);
        }
      }
    }
    if (!safe) {
      // Stop where the vehicle is: a trajectory of one place, zero velocity; the controller
      // brakes into it (its end deceleration) instead of waiting for its own timeout.
      t.library_index(-1);
      t.collision_cost(at_goal ? 0.0f : 1.0f);
      const Eigen::Vector3d hold(state->pos_w_m.x(), state->pos_w_m.y(), options_.height_w_m);
      for (int i = 0; i < 2; ++i) {
        msg::TrajectoryPoint p;
        p.t_from_start_s(i * 1.0);
        p.pos_w_m({hold.x(), hold.y(), hold.z()});
        p.vel_w_mps({0.0, 0.0, 0.0});
        p.yaw_rad(state->yaw_rad);
        t.points().push_back(p);
      }
      if (!at_goal) ++unsafe_;
    }
    ++plans_;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      planned_once_ = true;
      last_safe_ = safe;
      at_goal_ = at_goal;
    }
    trajectory_pub_.publish(t);
    publish_path(t);
  }

  /// Why every trajectory was refused: per hypothesis, how many collide and the closest clearance
  /// (rate-limited; the first of a run of refusals is what explains a stop).
  void log_unsafe(const PlanResult& r, const PlanRequest& req, const std::vector<std::vector<Eigen::Vector3f>>& occupied) {
    std::uint64_t suppressed = 0;
    if (!unsafe_log_.allow(&suppressed)) return;
    auto line = ctx_.log.warn();
    line << "no safe trajectory at (" << req.pos_w_m.x() << ", " << req.pos_w_m.y() << ") m, heading "
         << req.heading_rad << " rad:";
    for (int h = 0; h < r.hypotheses_used; ++h) {
      int blocked = 0;
      float closest_m = std::numeric_limits<float>::infinity();
      for (std::size_t j = 0; j < r.collides.size(); ++j) {
        if (r.collides[j][static_cast<std::size_t>(h)]) ++blocked;
        closest_m = std::min(closest_m, r.min_clearance_m[j][static_cast<std::size_t>(h)]);
      }
      line << " " << hypothesis_name(h) << " blocks " << blocked << "/" << r.collides.size() << " (closest clearance "
           << closest_m << " m";
      // The occupied voxel nearest the vehicle, relative to it: a spurious one at the vehicle
      // blocks every trajectory alike.
      if (static_cast<std::size_t>(h) < occupied.size() && !occupied[static_cast<std::size_t>(h)].empty()) {
        Eigen::Vector3f nearest = occupied[static_cast<std::size_t>(h)].front();
        const Eigen::Vector3f at = req.pos_w_m.cast<float>();
        for (const Eigen::Vector3f& v : occupied[static_cast<std::size_t>(h)])
          if ((v - at).norm() < (nearest - at).norm()) nearest = v;
        const Eigen::Vector3f d = nearest - at;
        line << ", nearest voxel at (" << d.x() << ", " << d.y() << ", " << d.z() << ") m of "
             << occupied[static_cast<std::size_t>(h)].size();
      }
      line << ")";
    }
    if (suppressed > 0) line << " (" << suppressed << " more not logged)";
  }

  void publish_path(const msg::Trajectory& t) {
    nav_msgs::msg::Path path;
    path.header().stamp().sec(static_cast<std::int32_t>(t.header().t_ns() / 1'000'000'000));
    path.header().stamp().nanosec(static_cast<std::uint32_t>(t.header().t_ns() % 1'000'000'000));
    path.header().frame_id("world");
    for (const msg::TrajectoryPoint& q : t.points()) {
      geometry_msgs::msg::PoseStamped ps;
      ps.header() = path.header();
      ps.pose().position().x(q.pos_w_m()[0]);
      ps.pose().position().y(q.pos_w_m()[1]);
      ps.pose().position().z(q.pos_w_m()[2]);
      ps.pose().orientation().z(std::sin(0.5 * q.yaw_rad()));
      ps.pose().orientation().w(std::cos(0.5 * q.yaw_rad()));
      path.poses().push_back(ps);
    }
    path_pub_.publish(path);
  }

  runtime::ComponentContext& ctx_;
  PlannerNodeOptions options_;
  TrajectoryLibrary library_;
  mutable std::mutex mutex_;
  std::optional<StateSample> state_;
  runtime::StampOrder state_order_{10'000'000'000, 20, runtime::StampOrder::Repeat::kAccept};
  runtime::StampOrder map_order_{10'000'000'000, 20};
  std::optional<std::int64_t> last_map_t_ns_;
  std::shared_ptr<const MapInput> last_map_;  // guarded by mutex_
  std::int64_t last_plan_t_ns_ = 0;           // guarded by mutex_
  std::mutex planning_mutex_;                 // one plan at a time (map callback, replan timer)
  std::int64_t last_trajectory_t_ns_ = 0;
  int previous_index_ = -1;
  std::optional<std::int64_t> first_plan_state_t_ns_;  // the take-off ramp's origin (state time)
  std::uint32_t seq_ = 0;
  bool planned_once_ = false, last_safe_ = true, at_goal_ = false;
  std::atomic<std::uint64_t>& plans_;
  std::atomic<std::uint64_t>& unsafe_;
  std::atomic<std::uint64_t>& stale_;
  std::atomic<std::uint64_t>& out_of_order_;
  std::atomic<std::uint64_t>& mode_mismatch_;
  std::atomic<std::uint64_t>& no_state_;
  std::atomic<std::uint64_t>& failed_;
  std::atomic<std::uint64_t>& replans_;
  runtime::RateLimiter mismatch_log_{std::chrono::seconds(10)}, fail_log_{std::chrono::seconds(5)},
      unsafe_log_{std::chrono::seconds(2)};
  runtime::Publisher<msg::TrajectoryPubSubType> trajectory_pub_;
  runtime::Publisher<nav_msgs::msg::PathPubSubType> path_pub_;
  runtime::Subscriber<msg::VehicleStatePubSubType> states_;
  runtime::Subscriber<msg::ObstacleMapPubSubType> maps_;
  std::jthread replan_thread_;
};

}  // namespace

}  // namespace mav::planner

int main(int argc, char** argv) {
  auto mode = std::make_shared<std::string>();
  mav::runtime::ComponentSpec spec;
  spec.name = "planner";
  spec.summary =
      "mav_planner: receding horizon over the 78-trajectory maximum-dispersion library, scored against the three "
      "depth hypotheses (seed Sec. IV-C, V-A)";
  spec.add_options = [mode](CLI::App& app) {
    app.add_option("--mode", *mode, "Fig. 9 comparison mode (overrides the config's mode)")
        ->check(CLI::IsMember({"multi", "single", "reactive", "oracle"}));
  };
  spec.create = [mode](mav::runtime::ComponentContext& ctx) -> std::unique_ptr<mav::runtime::Component> {
    return std::make_unique<mav::planner::PlannerComponent>(ctx, *mode);
  };
  return mav::runtime::run_component(argc, argv, spec);
}
