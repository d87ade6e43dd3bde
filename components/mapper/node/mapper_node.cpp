// mav_mapper: the base station's map (seed Sec. IV-C). Three OctoMaps — the depth map's mean
// and its nearer and farther interpretation (inverse depth mu +- sigma) — updated from every
// semi-dense depth map of the direct VO, placed with the vehicle's pose at the keyframe's stamp.
// Publishes, at every depth map, the occupied voxels around the vehicle for the planner
// (map/obstacles) and, at a low rate, the three trees in OctoMap's binary form for viewers
// (map/octomap); `--save DIR` writes them as .bt files that octovis opens when the node stops.
//
// Pose: the position and heading come from the vehicle's own state estimate (the frame the
// controller flies in: receding horizon needs a consistent relative pose, Sec. V-B), the tilt
// from the state estimator's gravity-referenced attitude (quat_w_b; the VO keyframe's rotation
// only for a state without one — it drifts in roll and pitch) — or, for the oracle's
// true depth, from the ground truth.
//
// Threads: DDS callbacks only copy inputs; one worker integrates the newest depth map (a map
// that arrives while the worker is busy replaces the waiting one, counted: the planner wants
// the newest, not all).
#include <cmath>
#include <condition_variable>
#include <filesystem>
#include <memory>
#include <iomanip>
#include <mutex>
#include <optional>
#include <sstream>
#include <thread>

#include <CLI/CLI.hpp>

#include "mapper_node_options.hpp"
#include "mav_geometry/pose_history.hpp"
#include "mav_mapper/multi_hypothesis_map.hpp"
#include "mav_mapper/true_depth.hpp"
#include "mav_mappingPubSubTypes.h"
#include "mav_msgconv/depth_map_conversions.hpp"
#include "mav_msgconv/sensor_conversions.hpp"
#include "mav_perceptionPubSubTypes.h"
#include "mav_runtime/component.hpp"
#include "mav_runtime/pubsub.hpp"
#include "mav_runtime/validators.hpp"
#include "mav_simPubSubTypes.h"
#include "mav_statePubSubTypes.h"
#include "sensor_msgsPubSubTypes.h"

namespace mav::mapper {

namespace {

constexpr std::int64_t kNsPerS = 1'000'000'000;

std::int64_t seconds_to_ns(double s) { return static_cast<std::int64_t>(std::llround(s * 1e9)); }

std::string stamp_text(std::int64_t t_ns) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(3) << 1e-9 * static_cast<double>(t_ns) << " s";
  return s.str();
}

Eigen::Isometry3d make_pose(const std::array<double, 3>& p, const std::array<double, 4>& q_xyzw) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::Quaterniond(q_xyzw[3], q_xyzw[0], q_xyzw[1], q_xyzw[2]).normalized().toRotationMatrix();
  T.translation() = Eigen::Vector3d(p[0], p[1], p[2]);
  return T;
}

double yaw_of(const Eigen::Matrix3d& R) { return std::atan2(R(1, 0), R(0, 0)); }

/// A depth map waiting for the worker, with what the worker needs to place it.
struct PendingDepth {
  DepthFrame frame;               // T_world_cam filled by the worker
  std::int64_t pose_t_ns = 0;     // the stamp whose pose places it (keyframe or truth frame)
  /// VO input: the keyframe's body attitude in the VO's frame, the source of the tilt (truth
  /// input: looked up from the ground truth at pose_t_ns instead).
  Eigen::Matrix3d R_ref_body = Eigen::Matrix3d::Identity();
};

template <typename Array>
bool all_finite(const Array& a) {
  for (const double v : a) {
    if (!std::isfinite(v)) return false;
  }
  return true;
}

/// Fig. 9's baselines as the mapper sees them: reactive = no memory (the latest depth map
/// alone), oracle = the simulator's true depth at the true pose (dense: every 4th pixel);
/// multi and single use the configured maps (single differs in the planner only).
MapperNodeOptions with_mode(MapperNodeOptions o, const std::string& mode) {
  if (mode == "reactive") o.mapper.memory = false;
  if (mode == "oracle") {
    o.input = "truth";
    o.mapper.pixel_stride = std::max(o.mapper.pixel_stride, 4);
  }
  o.mapper.validate();
  return o;
}

class MapperComponent final : public runtime::Component {
 public:
  MapperComponent(runtime::ComponentContext& ctx, const std::string& save_dir_flag, const std::string& mode_flag)
      : ctx_(ctx),
        options_(with_mode(MapperNodeOptions::from_config(ctx.config), mode_flag)),
        maps_(options_.mapper),
        integrated_(ctx.counters.get("depth.integrated")),
        dropped_busy_(ctx.counters.get("depth.dropped_busy")),
        stale_(ctx.counters.get("depth.stale")),
        out_of_order_(ctx.counters.get("depth.out_of_order")),
        no_pose_(ctx.counters.get("depth.no_pose")),
        wrong_size_(ctx.counters.get("depth.wrong_size")),
        states_refused_(ctx.counters.get("pose.refused")) {
    if (!save_dir_flag.empty()) options_.save_dir = save_dir_flag;
  }

  void start() override {
    auto& p = ctx_.participant;
    obstacles_pub_ =
        runtime::make_publisher<msg::ObstacleMapPubSubType>(p, ctx_.topic(runtime::Stream::kObstacleMap), "bulk");
    octomap_pub_ =
        runtime::make_publisher<msg::OccupancyMapPubSubType>(p, ctx_.topic(runtime::Stream::kOccupancyMap), "bulk");
    camera_info_ = runtime::make_subscriber<sensor_msgs::msg::CameraInfoPubSubType>(
        p, ctx_.topic(runtime::Stream::kFrontCameraInfo), "latched",
        [this](const sensor_msgs::msg::CameraInfo& m, const runtime::ReceiveInfo&) {
          std::lock_guard<std::mutex> lock(mutex_);
          camera_width_ = static_cast<int>(m.width());
          camera_height_ = static_cast<int>(m.height());
          camera_k_ = m.k();
          have_camera_ = true;
        },
        [](const sensor_msgs::msg::CameraInfo& m) { return runtime::check_camera_info(m); });
    states_ = runtime::make_subscriber<msg::VehicleStatePubSubType>(
        p, ctx_.topic(runtime::Stream::kState), "state_history",
        [this](const msg::VehicleState& m, const runtime::ReceiveInfo&) { on_state(m); },
        [this](const msg::VehicleState& m) -> std::optional<std::string> {
          if (m.vehicle_id() != ctx_.vehicle_id) return "state of vehicle '" + m.vehicle_id() + "'";
          if (!all_finite(m.pos_w_m()) || !std::isfinite(m.yaw_rad())) return "non-finite position or yaw";
          // No more than 10 s ahead of the last: one state decades ahead, once taken, would make
          // every true one "older than the newest" (mav fly --garbage).
          return state_order_.check(m.header().t_ns());
        });
    if (options_.input == "vo") {
      depth_ = runtime::make_subscriber<msg::DepthMapPubSubType>(
          p, ctx_.topic(runtime::Stream::kDepthMap), "bulk",
          [this](const msg::DepthMap& m, const runtime::ReceiveInfo&) { on_depth_map(m); },
          [this](const msg::DepthMap& m) -> std::optional<std::string> {
            if (auto bad = check_depth_map(m)) return bad;
            // Integration refuses a stamp not after the last integrated one; one from the future,
            // taken, would make every true depth map after it "out of order".
            if (auto bad = runtime::check_not_ahead(m.header().t_ns(), ctx_.clock.now_ns(), 5'000'000'000LL)) return bad;
            return runtime::check_not_ahead(m.keyframe_t_ns(), ctx_.clock.now_ns(), 5'000'000'000LL);
          });
    } else {
      truth_ = runtime::make_subscriber<msg::GroundTruthPubSubType>(
          p, ctx_.topic(runtime::Stream::kGroundTruth), "truth",
          [this](const msg::GroundTruth& m, const runtime::ReceiveInfo&) {
            std::lock_guard<std::mutex> lock(mutex_);
            if (truth_poses_.add(m.header().t_ns(), make_pose(m.pos_w_m(), m.quat_w_b())) !=
                geometry::PoseSampleStatus::kAccepted)
              ++states_refused_;
          },
          [this](const msg::GroundTruth& m) -> std::optional<std::string> {
            if (m.vehicle_id() != ctx_.vehicle_id) return "ground truth of vehicle '" + m.vehicle_id() + "'";
            if (!all_finite(m.pos_w_m()) || !all_finite(m.quat_w_b())) return "non-finite pose";
            return std::nullopt;
          });
      true_depth_ = runtime::make_subscriber<sensor_msgs::msg::ImagePubSubType>(
          p, ctx_.topic(runtime::Stream::kTrueDepth), "bulk",
          [this](const sensor_msgs::msg::Image& m, const runtime::ReceiveInfo&) { on_true_depth(m); },
          [](const sensor_msgs::msg::Image& m) -> std::optional<std::string> {
            if (auto e = runtime::check_image(m)) return e;
            if (m.encoding() != "16UC1" && m.encoding() != "32FC1")
              return "true depth encoding '" + m.encoding() + "', expected 16UC1 (mm) or 32FC1 (m)";
            return std::nullopt;
          });
    }
    // Lockstep: no worker, the depth map is integrated in its callback, before the tick is
    // acknowledged (the planner's next tick sees the map of this one).
    if (!ctx_.lockstep) worker_ = std::jthread([this](std::stop_token stop) { work(stop); });
  }

  void stop() override {
    worker_.request_stop();
    cv_.notify_all();
    if (worker_.joinable()) worker_.join();
    if (!options_.save_dir.empty()) {
      try {
        std::filesystem::create_directories(options_.save_dir);
        maps_.save_bt(options_.save_dir);
        ctx_.log.info() << "maps saved to " << options_.save_dir << " (mean.bt near.bt far.bt)";
      } catch (const std::exception& e) {
        ctx_.log.error() << "maps not saved to " << options_.save_dir << ": " << e.what();
      }
    }
  }

  runtime::Health health() const override {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!have_camera_) return {true, "waiting for the front camera_info"};
    if (frames_integrated_ == 0) return {true, "no depth map integrated yet"};
    return {};
  }

 private:
  void on_state(const msg::VehicleState& m) {
    if (!m.valid()) return;
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = Eigen::AngleAxisd(m.yaw_rad(), Eigen::Vector3d::UnitZ()).toRotationMatrix();
    T.translation() = Eigen::Vector3d(m.pos_w_m()[0], m.pos_w_m()[1], m.pos_w_m()[2]);
    const auto& q = m.quat_w_b();
    const Eigen::Quaterniond q_w_b(q[3], q[0], q[1], q[2]);
    const bool has_attitude = std::abs(q_w_b.norm() - 1.0) < 1e-3;
    if (has_attitude) {
      // The estimator's gravity-referenced tilt with the state's own heading.
      const Eigen::Matrix3d R = q_w_b.normalized().toRotationMatrix();
      T.linear() = Eigen::AngleAxisd(m.yaw_rad() - yaw_of(R), Eigen::Vector3d::UnitZ()).toRotationMatrix() * R;
    }
    std::lock_guard<std::mutex> lock(mutex_);
    state_has_attitude_ = has_attitude;
    // The estimator publishes camera-rate and IMU-rate states; equal stamps are the same state.
    if (poses_.newest_t_ns() && m.header().t_ns() <= *poses_.newest_t_ns()) return;
    if (poses_.add(m.header().t_ns(), T) != geometry::PoseSampleStatus::kAccepted) ++states_refused_;
  }

  std::optional<std::string> check_depth_map(const msg::DepthMap& m) const {
    if (m.vehicle_id() != ctx_.vehicle_id) return "depth map of vehicle '" + m.vehicle_id() + "'";
    if (auto bad = msgconv::check_depth_pixels(m)) return bad;
    if (!std::isfinite(m.fx_px()) || !std::isfinite(m.fy_px()) || m.fx_px() <= 0 || m.fy_px() <= 0 ||
        !std::isfinite(m.cx_px()) || !std::isfinite(m.cy_px()))
      return "depth map intrinsics not finite and positive";
    if (!all_finite(m.keyframe_pos_w_m()) || !all_finite(m.keyframe_quat_w_c())) return "non-finite keyframe pose";
    return std::nullopt;
  }

  void on_depth_map(const msg::DepthMap& m) {
    PendingDepth d;
    d.frame.t_ns = m.header().t_ns();
    d.frame.width = static_cast<int>(m.width());
    d.frame.height = static_cast<int>(m.height());
    d.frame.fx_px = m.fx_px();
    d.frame.fy_px = m.fy_px();
    d.frame.cx_px = m.cx_px();
    d.frame.cy_px = m.cy_px();
    msgconv::DenseDepth dense = msgconv::to_dense_depth(m);
    d.frame.inv_depth_per_m = std::move(dense.inv_depth_per_m);
    d.frame.inv_depth_var = std::move(dense.inv_depth_var);
    d.pose_t_ns = m.keyframe_t_ns() > 0 ? m.keyframe_t_ns() : m.header().t_ns();
    d.R_ref_body = make_pose(m.keyframe_pos_w_m(), m.keyframe_quat_w_c()).linear() *
                   options_.T_body_cam.linear().transpose();
    offer(std::move(d));
  }

  void on_true_depth(const sensor_msgs::msg::Image& m) {
    msgconv::ImageResult r = msgconv::to_gray_or_float(m);
    if (!r.ok() || r.image.type() != CV_32FC1) return;
    PendingDepth d;
    d.frame.t_ns = msgconv::stamp_ns(m.header().stamp());
    d.frame.width = r.image.cols;
    d.frame.height = r.image.rows;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!have_camera_) return;
      d.frame.fx_px = camera_k_[0];
      d.frame.fy_px = camera_k_[4];
      d.frame.cx_px = camera_k_[2];
      d.frame.cy_px = camera_k_[5];
    }
    // True depth -> inverse depth, with the configured relative sigma for the near and far maps
    // (0: the three hypotheses coincide).
    set_inverse_depth_from_truth(r.image, options_.truth_relative_depth_sigma, d.frame);
    d.pose_t_ns = d.frame.t_ns;
    offer(std::move(d));
  }

  void offer(PendingDepth d) {
    if (ctx_.lockstep) {
      integrate(std::move(d));
      return;
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (pending_) ++dropped_busy_;
      pending_ = std::move(d);
    }
    cv_.notify_one();
  }

  /// The camera pose of a depth map, or a reason it cannot be placed.
  std::optional<Eigen::Isometry3d> place(const PendingDepth& d, std::string& why) {
    // The VO refines one keyframe's depth for as long as the vehicle gives it no reason for a new
    // one — a hovering vehicle, for minutes. Its pose is looked up once, while the history still
    // holds it, and kept: otherwise every depth map of a keyframe older than the history is
    // dropped, the planner gets no map and the vehicle holds forever (seen in a flight).
    std::optional<Eigen::Isometry3d> T_world_body;
    if (keyframe_pose_ && keyframe_pose_->first == d.pose_t_ns) {
      T_world_body = keyframe_pose_->second;
    } else {
      T_world_body = poses_.at(d.pose_t_ns, seconds_to_ns(options_.pose_tolerance_s));
      if (T_world_body) keyframe_pose_ = std::pair{d.pose_t_ns, *T_world_body};
    }
    if (!T_world_body) {
      why = "no vehicle pose at its keyframe's stamp " + stamp_text(d.pose_t_ns) + " (states held: " +
            (poses_.oldest_t_ns() ? stamp_text(*poses_.oldest_t_ns()) + " to " + stamp_text(*poses_.newest_t_ns())
                                  : std::string("none")) + ")";
      return std::nullopt;
    }
    if (options_.input != "truth" && state_has_attitude_) {
      // Position, heading and tilt all from the state estimate: the VO's own rotation has no
      // gravity reference and drifts in roll and pitch over a long flight; a few degrees of
      // roll raise the ground on one side into the planner's height band, and the vehicle
      // turned away from that phantom wall again and again (loops, 90-degree detours).
      return *T_world_body * options_.T_body_cam;
    }
    Eigen::Matrix3d R_ref_body = d.R_ref_body;
    if (options_.input == "truth") {
      // The oracle's depth is perfect, its pose is still the vehicle's own: the true depth goes
      // into the frame the controller flies in (a drifting estimate would otherwise shift the
      // true map against the plan by the drift); only the tilt comes from the truth.
      const auto T_true = truth_poses_.at(d.pose_t_ns, seconds_to_ns(options_.pose_tolerance_s));
      if (!T_true) {
        why = "no ground-truth attitude at its stamp";
        return std::nullopt;
      }
      R_ref_body = T_true->linear();
    }
    // Heading and position from the state; tilt from the VO or the truth (see the file comment).
    const Eigen::Matrix3d R_tilt =
        Eigen::AngleAxisd(-yaw_of(R_ref_body), Eigen::Vector3d::UnitZ()).toRotationMatrix() * R_ref_body;
    Eigen::Isometry3d T = *T_world_body;
    T.linear() = Eigen::AngleAxisd(yaw_of(T_world_body->linear()), Eigen::Vector3d::UnitZ()).toRotationMatrix() * R_tilt;
    return T * options_.T_body_cam;
  }

  void work(std::stop_token stop) {
    while (!stop.stop_requested()) {
      PendingDepth d;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        cv_.wait(lock, [&] { return stop.stop_requested() || pending_.has_value(); });
        if (stop.stop_requested()) return;
        d = std::move(*pending_);
        pending_.reset();
      }
      integrate(std::move(d));
    }
  }

  /// Places the depth map at the vehicle's pose of its keyframe and inserts it into the three
  /// maps, or drops it with the reason counted and logged.
  void integrate(PendingDepth d) {
    std::optional<Eigen::Isometry3d> T_world_cam;
    std::string why;
    int cam_w = 0, cam_h = 0;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      cam_w = have_camera_ ? camera_width_ : 0;
      cam_h = have_camera_ ? camera_height_ : 0;
      const auto newest = poses_.newest_t_ns();
      if (newest && *newest - d.frame.t_ns > seconds_to_ns(options_.max_depth_age_s)) {
        ++stale_;
        log_drop(std::to_string(1e-9 * static_cast<double>(*newest - d.frame.t_ns)) +
                 " s older than the newest vehicle state (max_depth_age_s " +
                 config::format_number(options_.max_depth_age_s) + ")");
        return;
      }
      if (last_integrated_t_ns_ && d.frame.t_ns <= *last_integrated_t_ns_) {
        ++out_of_order_;
        log_drop("stamp not after the last integrated one");
        return;
      }
      T_world_cam = place(d, why);
    }
    if (!T_world_cam) {
      ++no_pose_;
      log_drop(why);
      return;
    }
    d.frame.T_world_cam = *T_world_cam;
    const std::string bad = check_depth_frame(d.frame, cam_w, cam_h);
    if (!bad.empty()) {
      ++wrong_size_;
      log_drop(bad);
      return;
    }
    const Eigen::Vector3d body_w = (*T_world_cam * options_.T_body_cam.inverse()).translation();
    if (d.frame.t_ns >= next_crop_ns_) {
      maps_.crop_to_window(body_w);
      next_crop_ns_ = d.frame.t_ns + seconds_to_ns(options_.crop_period_s);
    }
    maps_.insert(d.frame);
    ++integrated_;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      last_integrated_t_ns_ = d.frame.t_ns;
      ++frames_integrated_;
    }
    publish_obstacles(d.frame, body_w, yaw_of((*T_world_cam * options_.T_body_cam.inverse()).linear()));
    if (options_.octomap_rate_hz > 0.0 && d.frame.t_ns >= next_octomap_ns_) {
      publish_octomaps(d.frame.t_ns, body_w);
      next_octomap_ns_ = d.frame.t_ns + static_cast<std::int64_t>(1e9 / options_.octomap_rate_hz);
    }
  }

  void log_drop(const std::string& why) {
    std::uint64_t suppressed = 0;
    if (!drop_log_.allow(&suppressed)) return;
    auto line = ctx_.log.warn();
    line << "depth map dropped: " << why;
    if (suppressed > 0) line << " (" << suppressed << " more drops not logged)";
  }

  void publish_obstacles(const DepthFrame& f, const Eigen::Vector3d& body_w, double yaw_rad) {
    msg::ObstacleMap m;
    m.vehicle_id(ctx_.vehicle_id);
    m.header().t_ns(f.t_ns);
    m.header().seq(obstacle_seq_++);
    m.header().frame_id("world");
    m.resolution_m(options_.mapper.resolution_m);
    m.vehicle_pos_w_m({body_w.x(), body_w.y(), body_w.z()});
    m.vehicle_yaw_rad(yaw_rad);
    m.half_extent_xy_m(options_.obstacles_half_xy_m);
    m.half_extent_z_m(options_.obstacles_half_z_m);
    std::vector<float> xyz;
    for (int h = 0; h < kHypothesisCount; ++h) {
      const std::vector<Eigen::Vector3f> c = maps_.occupied_centers(static_cast<Hypothesis>(h), body_w,
                                                                    options_.obstacles_half_xy_m,
                                                                    options_.obstacles_half_z_m);
      m.counts()[static_cast<std::size_t>(h)] = static_cast<std::uint32_t>(c.size());
      for (const Eigen::Vector3f& p : c) xyz.insert(xyz.end(), {p.x(), p.y(), p.z()});
    }
    m.occupied_w_m(std::move(xyz));
    m.frames_integrated(static_cast<std::uint32_t>(frames_integrated_));
    m.memory(options_.mapper.memory);
    obstacles_pub_.publish(m);
  }

  void publish_octomaps(std::int64_t t_ns, const Eigen::Vector3d& body_w) {
    for (int h = 0; h < kHypothesisCount; ++h) {
      msg::OccupancyMap m;
      m.vehicle_id(ctx_.vehicle_id);
      m.hypothesis(static_cast<msg::DepthHypothesis>(h));
      m.header().t_ns(t_ns);
      m.header().seq(octomap_seq_);
      m.header().frame_id("world");
      m.resolution_m(options_.mapper.resolution_m);
      m.origin_w_m({body_w.x(), body_w.y(), body_w.z()});
      m.octree_id("OcTree");
      m.binary(true);
      m.data(maps_.to_binary(static_cast<Hypothesis>(h)));
      octomap_pub_.publish(m);
    }
    ++octomap_seq_;
  }

  runtime::ComponentContext& ctx_;
  MapperNodeOptions options_;
  MultiHypothesisMap maps_;  // the worker's alone (and stop()'s after the worker ended)
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::optional<PendingDepth> pending_;
  geometry::PoseHistory poses_{4096};        // ~20 s of the 200 Hz state stream
  runtime::StampOrder state_order_{10'000'000'000, 20, runtime::StampOrder::Repeat::kAccept};
  std::optional<std::pair<std::int64_t, Eigen::Isometry3d>> keyframe_pose_;
  bool state_has_attitude_ = false;  // the state estimator publishes its attitude (quat_w_b)  // (stamp, body pose) of the last keyframe placed
  geometry::PoseHistory truth_poses_{4096};  // truth input: ~20 s of the 200 Hz ground truth
  bool have_camera_ = false;
  int camera_width_ = 0, camera_height_ = 0;
  std::array<double, 9> camera_k_{};
  std::optional<std::int64_t> last_integrated_t_ns_;
  std::int64_t next_octomap_ns_ = 0, next_crop_ns_ = 0;  // the integrating thread's alone
  std::uint64_t frames_integrated_ = 0;
  std::uint32_t obstacle_seq_ = 0, octomap_seq_ = 0;
  std::atomic<std::uint64_t>& integrated_;
  std::atomic<std::uint64_t>& dropped_busy_;
  std::atomic<std::uint64_t>& stale_;
  std::atomic<std::uint64_t>& out_of_order_;
  std::atomic<std::uint64_t>& no_pose_;
  std::atomic<std::uint64_t>& wrong_size_;
  std::atomic<std::uint64_t>& states_refused_;
  runtime::Publisher<msg::ObstacleMapPubSubType> obstacles_pub_;
  runtime::Publisher<msg::OccupancyMapPubSubType> octomap_pub_;
  runtime::Subscriber<sensor_msgs::msg::CameraInfoPubSubType> camera_info_;
  runtime::Subscriber<msg::VehicleStatePubSubType> states_;
  runtime::Subscriber<msg::DepthMapPubSubType> depth_;
  runtime::Subscriber<msg::GroundTruthPubSubType> truth_;
  runtime::Subscriber<sensor_msgs::msg::ImagePubSubType> true_depth_;
  runtime::RateLimiter drop_log_{std::chrono::seconds(5)};
  std::jthread worker_;
};

}  // namespace

}  // namespace mav::mapper

int main(int argc, char** argv) {
  auto save_dir = std::make_shared<std::string>();
  auto mode = std::make_shared<std::string>();
  mav::runtime::ComponentSpec spec;
  spec.name = "mapper";
  spec.summary =
      "mav_mapper: three OctoMaps (mean, near, far depth hypotheses) from the VO's semi-dense depth; obstacles for "
      "the planner, binary trees for viewers (seed Sec. IV-C)";
  spec.add_options = [save_dir, mode](CLI::App& app) {
    app.add_option("--save", *save_dir, "write mean.bt, near.bt, far.bt (octovis) into DIR when stopping");
    app.add_option("--mode", *mode, "Fig. 9 comparison mode: reactive = no map memory, oracle = true depth")
        ->check(CLI::IsMember({"multi", "single", "reactive", "oracle"}));
  };
  spec.create = [save_dir, mode](mav::runtime::ComponentContext& ctx) -> std::unique_ptr<mav::runtime::Component> {
    return std::make_unique<mav::mapper::MapperComponent>(ctx, *save_dir, *mode);
  };
  return mav::runtime::run_component(argc, argv, spec);
}
