// mav_state_estimator: the vehicle's state from the downward camera, IMU and laser altimeter
// (seed Sec. V-B). Publishes the vehicle state at the camera rate and IMU-propagated in between
// (>= 100 Hz, for the controller), and nav_msgs/Odometry for ROS 2 tools. The three input topics
// are merged into one time order (the estimator's requirement) by a small reorder queue paced by
// the IMU; every refused input is counted and logged, and the node keeps running.
//
// Restarts (issue 9): the estimate is checkpointed (state_checkpoint.hpp) and the sensors keep 5 s
// of their streams (transient-local "sensor_history"/"imu_history"). A new instance gathers what
// it gets for catch_up_wait_s, starts from the checkpoint when the inputs reach it, replays
// everything newer in one time order without publishing, and publishes the present state: the
// world frame stays the one everything downstream flies in.
#include <array>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <variant>

#include "estimator_node_options.hpp"
#include "mav_msgconv/sensor_conversions.hpp"
#include "mav_runtime/component.hpp"
#include "mav_runtime/pubsub.hpp"
#include "mav_runtime/validators.hpp"
#include "mav_state_estimator/state_checkpoint.hpp"
#include "mav_state_estimator/state_estimator.hpp"
#include "mav_statePubSubTypes.h"
#include "nav_msgsPubSubTypes.h"
#include "sensor_msgsPubSubTypes.h"

namespace mav::state_estimator {

namespace {

using Input = std::variant<ImuInput, RangeInput, FrameInput>;
/// Queue order: stamp, then the IMU first at equal stamps (the estimator's requirement).
using QueueKey = std::pair<std::int64_t, int>;
constexpr int kImuFirst = 0, kAfterImu = 1;

msg::VehicleState to_msg(const VehicleStateEstimate& s, const std::string& vehicle, std::uint32_t seq) {
  msg::VehicleState m;
  m.vehicle_id(vehicle);
  m.header().t_ns(s.t_ns);
  m.header().seq(seq);
  m.header().frame_id("world");
  m.pos_w_m({s.pos_w_m.x(), s.pos_w_m.y(), s.pos_w_m.z()});
  m.vel_w_mps({s.vel_w_mps.x(), s.vel_w_mps.y(), s.vel_w_mps.z()});
  m.yaw_rad(s.yaw_rad);
  m.yaw_rate_radps(s.yaw_rate_radps);
  m.height_agl_m(s.height_agl_m);
  m.covariance(s.covariance_row_major());
  m.source(s.source == StateSource::kCameraUpdate ? msg::STATE_CAMERA_UPDATE : msg::STATE_IMU_PROPAGATED);
  m.valid(s.valid);
  const Eigen::Quaterniond q = s.q_world_body.normalized();
  m.quat_w_b({q.x(), q.y(), q.z(), q.w()});
  return m;
}

/// nav_msgs/Odometry: pose in the world, twist in the body frame (ROS 2's convention).
nav_msgs::msg::Odometry to_odometry(const VehicleStateEstimate& s) {
  nav_msgs::msg::Odometry m;
  m.header().stamp().sec(static_cast<std::int32_t>(s.t_ns / 1'000'000'000));
  m.header().stamp().nanosec(static_cast<std::uint32_t>(s.t_ns % 1'000'000'000));
  m.header().frame_id("world");
  m.child_frame_id("body");
  auto& pose = m.pose().pose();
  pose.position().x(s.pos_w_m.x());
  pose.position().y(s.pos_w_m.y());
  pose.position().z(s.pos_w_m.z());
  pose.orientation().x(s.q_world_body.x());
  pose.orientation().y(s.q_world_body.y());
  pose.orientation().z(s.q_world_body.z());
  pose.orientation().w(s.q_world_body.w());
  const Eigen::Vector3d v_body = s.q_world_body.conjugate() * s.vel_w_mps;
  m.twist().twist().linear().x(v_body.x());
  m.twist().twist().linear().y(v_body.y());
  m.twist().twist().linear().z(v_body.z());
  m.twist().twist().angular().z(s.yaw_rate_radps);
  std::array<double, 36> pose_cov{}, twist_cov{};
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) {
      pose_cov[r * 6 + c] = s.covariance(r, c);
      twist_cov[r * 6 + c] = s.covariance(3 + r, 3 + c);  // world-frame velocity covariance (yaw-rotated)
    }
  }
  pose_cov[35] = s.covariance(6, 6);
  m.pose().covariance(pose_cov);
  m.twist().covariance(twist_cov);
  return m;
}

class EstimatorComponent final : public runtime::Component {
 public:
  explicit EstimatorComponent(runtime::ComponentContext& ctx)
      : ctx_(ctx),
        options_(EstimatorNodeOptions::from_config(ctx.config)),
        imu_publish_period_ns_(static_cast<std::int64_t>(std::llround(1e9 / options_.imu_publish_rate_hz))),
        waiting_for_camera_info_(ctx.counters.get("inputs.waiting_for_camera_info")),
        reorder_dropped_(ctx.counters.get("inputs.reorder_dropped")),
        estimator_rejected_(ctx.counters.get("inputs.rejected_by_estimator")),
        frames_ignored_(ctx.counters.get("frames.ignored")),
        late_history_(ctx.counters.get("inputs.history_after_replay")) {
    options_.estimator.validate();
  }

  void start() override {
    auto& p = ctx_.participant;
    checkpoint_path_ = options_.checkpoint_file == "auto"
                           ? (std::filesystem::temp_directory_path() /
                              ("mav_state_estimator_" + ctx_.vehicle_id + "_domain" +
                               std::to_string(p.options().domain_id) + ".checkpoint"))
                                 .string()
                           : options_.checkpoint_file;
    if (!checkpoint_path_.empty()) {
      try {
        restore_ = read_checkpoint(checkpoint_path_);
        if (restore_) {
          ctx_.log.info() << "checkpoint " << checkpoint_path_ << " at t = " << 1e-9 * static_cast<double>(restore_->t_ns)
                          << " s: resuming from it if the sensors' history reaches it";
        }
      } catch (const std::runtime_error& e) {
        ctx_.log.warn() << e.what() << "; starting a new frame";
      }
    }
    state_pub_ = runtime::make_publisher<msg::VehicleStatePubSubType>(p, ctx_.topic(runtime::Stream::kState), "state_history");
    if (options_.publish_odometry) {
      odom_pub_ = runtime::make_publisher<nav_msgs::msg::OdometryPubSubType>(p, ctx_.topic(runtime::Stream::kOdometry),
                                                                             "state");
    }
    camera_info_ = runtime::make_subscriber<sensor_msgs::msg::CameraInfoPubSubType>(
        p, ctx_.topic(runtime::Stream::kDownCameraInfo), "latched",
        [this](const sensor_msgs::msg::CameraInfo& m, const runtime::ReceiveInfo&) { on_camera_info(m); },
        [](const sensor_msgs::msg::CameraInfo& m) { return runtime::check_camera_info(m); });
    imu_ = runtime::make_subscriber<sensor_msgs::msg::ImuPubSubType>(
        p, ctx_.topic(runtime::Stream::kImu), "imu_history",
        [this](const sensor_msgs::msg::Imu& m, const runtime::ReceiveInfo&) { on_imu(msgconv::to_imu_reading(m)); },
        [this](const sensor_msgs::msg::Imu& m) -> std::optional<std::string> {
          if (auto bad = runtime::check_imu(m)) return bad;
          return imu_order_.check(msgconv::stamp_ns(m.header().stamp()));
        });
    range_ = runtime::make_subscriber<sensor_msgs::msg::RangePubSubType>(
        p, ctx_.topic(runtime::Stream::kRange), "sensor_history",
        [this](const sensor_msgs::msg::Range& m, const runtime::ReceiveInfo&) {
          const msgconv::RangeReading r = msgconv::to_range_reading(m);
          enqueue(r.t_ns, RangeInput{r.t_ns, r.range_m});
        },
        [this](const sensor_msgs::msg::Range& m) -> std::optional<std::string> {
          if (auto bad = runtime::check_range(m)) return bad;
          return range_order_.check(msgconv::stamp_ns(m.header().stamp()));
        });
    images_ = runtime::make_subscriber<sensor_msgs::msg::ImagePubSubType>(
        p, ctx_.topic(runtime::Stream::kDownImage), "sensor_history",
        [this](const sensor_msgs::msg::Image& m, const runtime::ReceiveInfo&) {
          msgconv::ImageResult image = msgconv::to_gray_or_float(m);
          if (!image.ok() || image.image.type() != CV_8UC1) {
            ++estimator_rejected_;
            ctx_.log.warn() << "down camera frame refused: " << (image.ok() ? "not an 8-bit image" : image.error);
            return;
          }
          const std::int64_t t = msgconv::stamp_ns(m.header().stamp());
          enqueue(t, FrameInput{t, std::move(image.image)});
        },
        [this](const sensor_msgs::msg::Image& m) -> std::optional<std::string> {
          if (auto bad = runtime::check_image(m)) return bad;
          return image_order_.check(msgconv::stamp_ns(m.header().stamp()));
        });
  }

  void stop() override {
    images_.reset();
    range_.reset();
    imu_.reset();
    camera_info_.reset();
    // A clean stop ends the flight's frame: the next start is a new flight, not a restart.
    if (!checkpoint_path_.empty()) {
      std::error_code ec;
      std::filesystem::remove(checkpoint_path_, ec);
    }
  }

  runtime::Health health() const override {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!estimator_) return {true, "waiting for the down camera's camera_info"};
    const VehicleStateEstimate s = estimator_->state();
    if (!s.valid) return {true, "not initialised (no IMU yet)"};
    const double vel_sigma = std::sqrt(std::max(s.covariance(3, 3), s.covariance(4, 4)));
    if (vel_sigma > 0.5) return {true, "velocity uncertain (sigma " + std::to_string(vel_sigma) + " m/s): coasting"};
    return {};
  }

 private:
  void on_camera_info(const sensor_msgs::msg::CameraInfo& m) {
    std::string error;
    const auto model = msgconv::to_camera_model(m, error);
    std::lock_guard<std::mutex> lock(mutex_);
    if (!model) {
      ctx_.log.warn() << "down camera_info refused: " << error;
      return;
    }
    DownCameraModel& cam = options_.estimator.camera;
    const bool same = estimator_ && cam.width_px == model->width_px && cam.height_px == model->height_px &&
                      cam.fx_px == model->fx_px && cam.fy_px == model->fy_px && cam.cx_px == model->cx_px &&
                      cam.cy_px == model->cy_px;
    if (same) return;  // the latched sample again
    if (model->has_distortion()) {
      ctx_.log.warn() << "down camera has lens distortion; the flow estimator assumes a rectified image";
    }
    cam.width_px = model->width_px;
    cam.height_px = model->height_px;
    cam.fx_px = model->fx_px;
    cam.fy_px = model->fy_px;
    cam.cx_px = model->cx_px;
    cam.cy_px = model->cy_px;
    estimator_ = std::make_unique<StateEstimator>(options_.estimator);
    queue_.clear();
    catching_up_ = true;
    catch_up_deadline_.reset();
    ctx_.log.info() << "down camera " << cam.width_px << "x" << cam.height_px << ", fx " << cam.fx_px
                    << " px: estimator (re)started";
  }

  void on_imu(const msgconv::ImuReading& r) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!estimator_) {
      ++waiting_for_camera_info_;
      return;
    }
    if (catching_up_) {
      gather({r.t_ns, kImuFirst}, ImuInput{r.t_ns, r.gyro_radps, r.accel_mps2});
      return;
    }
    if (r.t_ns <= replayed_up_to_ns_) {
      ++late_history_;
      return;
    }
    last_imu_t_ns_ = std::max(last_imu_t_ns_, r.t_ns);
    const InputResult result = estimator_->on_imu(ImuInput{r.t_ns, r.gyro_radps, r.accel_mps2});
    note(result, "imu");
    if (result.state && r.t_ns - last_imu_publish_ns_ >= imu_publish_period_ns_ - imu_publish_period_ns_ / 10) {
      last_imu_publish_ns_ = r.t_ns;
      publish(*result.state);
    }
    drain(last_imu_t_ns_);
  }

  void enqueue(std::int64_t t_ns, Input input) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!estimator_) {
      ++waiting_for_camera_info_;
      return;
    }
    if (catching_up_) {
      gather({t_ns, kAfterImu}, std::move(input));
      return;
    }
    if (t_ns <= replayed_up_to_ns_) {
      ++late_history_;  // the rest of a history burst after the replay ended: already past
      return;
    }
    queue_.emplace(QueueKey{t_ns, kAfterImu}, std::move(input));
    if (queue_.size() > options_.reorder_capacity) {
      queue_.erase(queue_.begin());  // the IMU has stopped: keep the newest
      ++reorder_dropped_;
    }
    drain(last_imu_t_ns_);
  }

  /// Start-up: everything waits (the history's bursts come in any order) until catch_up_wait_s
  /// after the first input; then the checkpoint, if the inputs reach it, and one replay.
  void gather(QueueKey key, Input input) {
    const auto now = std::chrono::steady_clock::now();
    if (!catch_up_deadline_) {
      first_input_at_ = now;
      // Lockstep never restarts a component, and a wall-clock wait would make the flight depend on
      // the machine's speed: no gathering there.
      const double wait_s = ctx_.lockstep ? 0.0 : restore_ ? options_.checkpoint_max_wait_s : options_.catch_up_wait_s;
      catch_up_deadline_ = now + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                     std::chrono::duration<double>(wait_s));
    }
    queue_.emplace(key, std::move(input));
    const int kind = std::holds_alternative<ImuInput>(queue_.find(key)->second)     ? 0
                     : std::holds_alternative<RangeInput>(queue_.find(key)->second) ? 1
                                                                                     : 2;
    oldest_ns_[kind] = std::min(oldest_ns_[kind], key.first);
    newest_ns_[kind] = std::max(newest_ns_[kind], key.first);
    // With a checkpoint, wait (up to checkpoint_max_wait_s) until the history of every stream
    // spans it — back to its stamp (the camera and altimeter to a period after) and on past it —
    // then 0.1 s more for the rest of the bursts.
    if (restore_ && !history_spans_checkpoint_) {
      const std::int64_t t = restore_->t_ns;
      history_spans_checkpoint_ = oldest_ns_[0] <= t && oldest_ns_[1] <= t + 100'000'000 &&
                                  oldest_ns_[2] <= t + 40'000'000 && newest_ns_[0] > t && newest_ns_[1] > t &&
                                  newest_ns_[2] > t && covered_since(t);
      if (history_spans_checkpoint_) {
        catch_up_deadline_ = std::min(*catch_up_deadline_, now + std::chrono::milliseconds(100));
      }
    }
    if (now >= *catch_up_deadline_) finish_catch_up();
  }

  /// No hole in the gathered inputs from `t_ns` on: live samples arrive at once, the history
  /// after them, so the newest stamp alone says nothing. Holes: > 2.5 periods of the IMU (200
  /// Hz), the altimeter (20 Hz), the down camera (50 Hz).
  bool covered_since(std::int64_t t_ns) const {
    constexpr std::array<std::int64_t, 3> kMaxHoleNs{12'500'000, 125'000'000, 50'000'000};
    std::array<std::int64_t, 3> last{t_ns, t_ns, t_ns};
    for (auto it = queue_.lower_bound(QueueKey{t_ns, kImuFirst}); it != queue_.end(); ++it) {
      const int kind = std::holds_alternative<ImuInput>(it->second) ? 0 : std::holds_alternative<RangeInput>(it->second) ? 1 : 2;
      if (it->first.first - last[kind] > kMaxHoleNs[kind]) return false;
      last[kind] = it->first.first;
    }
    return true;
  }

  void finish_catch_up() {
    catching_up_ = false;
    const std::int64_t first = queue_.begin()->first.first, last = queue_.rbegin()->first.first;
    if (restore_) {
      const StateCheckpoint c = *restore_;
      restore_.reset();
      if (last >= c.t_ns && last - c.t_ns <= static_cast<std::int64_t>(options_.checkpoint_max_age_s * 1e9)) {
        InitialState init;
        init.q_world_body = c.q_world_body;
        init.pos_w_m = c.pos_w_m;
        init.vel_w_mps = c.vel_w_mps;
        estimator_->initialize(init);
        queue_.erase(queue_.begin(), queue_.lower_bound(QueueKey{c.t_ns + 1, kImuFirst}));
        ctx_.log.info() << "resumed after " << std::chrono::duration<double>(std::chrono::steady_clock::now() - first_input_at_).count()
                        << " s of gathering from the checkpoint at t = " << 1e-9 * static_cast<double>(c.t_ns) << " s, position ("
                        << c.pos_w_m.x() << ", " << c.pos_w_m.y() << ") m; replaying " << queue_.size()
                        << " inputs up to t = " << 1e-9 * static_cast<double>(last) << " s"
                        << (first > c.t_ns ? " (the history starts " + std::to_string(1e-9 * double(first - c.t_ns)) +
                                                 " s after it: a gap)"
                                           : "");
      } else {
        ctx_.log.warn() << "checkpoint at t = " << 1e-9 * static_cast<double>(c.t_ns)
                        << " s not used: the inputs end at t = " << 1e-9 * static_cast<double>(last)
                        << " s (another flight, or older than " << options_.checkpoint_max_age_s
                        << " s); starting a new frame";
      }
    }
    // One replay in time order. Its camera-rate states are published (in stamp order, so the
    // controller ends on the present one): the mapper places a depth map at its keyframe's stamp,
    // and a hovering VO keeps its first keyframe, taken while this node gathered — with no state
    // from then the mapper dropped every depth map and the vehicle held until the pilot counted
    // it stuck (link_outage_flight_test). The IMU-rate states of the replay are left out.
    replaying_ = true;
    if (!queue_.empty()) replayed_up_to_ns_ = queue_.rbegin()->first.first;
    while (!queue_.empty()) {
      Input input = std::move(queue_.begin()->second);
      queue_.erase(queue_.begin());
      feed(input);
    }
    replaying_ = false;
    const VehicleStateEstimate s = estimator_->state();
    if (s.valid) publish(s);
  }

  void feed(Input& input) {
    if (auto* imu = std::get_if<ImuInput>(&input)) {
      last_imu_t_ns_ = std::max(last_imu_t_ns_, imu->t_ns);
      note(estimator_->on_imu(*imu), "imu");
    } else if (auto* range = std::get_if<RangeInput>(&input)) {
      note(estimator_->on_range(*range), "range");
    } else {
      const InputResult result = estimator_->on_frame(std::get<FrameInput>(input));
      note(result, "frame");
      if (result.status == InputStatus::kIgnored) ++frames_ignored_;
      if (result.state) publish(*result.state);
    }
  }

  /// Feeds every waiting input the IMU has reached, in stamp order (IMU first at equal stamps).
  void drain(std::int64_t up_to_ns) {
    while (!queue_.empty() && queue_.begin()->first.first <= up_to_ns) {
      Input input = std::move(queue_.begin()->second);
      queue_.erase(queue_.begin());
      feed(input);
    }
  }

  void note(const InputResult& result, const char* stream) {
    if (result.status != InputStatus::kRejected) return;
    ++estimator_rejected_;
    ctx_.log.warn() << stream << " input refused by the estimator: " << result.reason;
  }

  void publish(const VehicleStateEstimate& s) {
    if (replaying_ && s.source != StateSource::kCameraUpdate) return;
    if (!checkpoint_path_.empty() && s.valid && s.source == StateSource::kCameraUpdate &&
        s.t_ns - last_checkpoint_t_ns_ >= static_cast<std::int64_t>(options_.checkpoint_period_s * 1e9)) {
      last_checkpoint_t_ns_ = s.t_ns;
      try {
        write_checkpoint(checkpoint_path_, {s.t_ns, s.pos_w_m, s.vel_w_mps, s.q_world_body});
      } catch (const std::runtime_error& e) {
        if (!checkpoint_warned_) ctx_.log.warn() << e.what() << " (a restart will begin a new frame)";
        checkpoint_warned_ = true;
      }
    }
    state_pub_.publish(to_msg(s, ctx_.vehicle_id, seq_++));
    if (options_.publish_odometry && s.source == StateSource::kCameraUpdate) odom_pub_.publish(to_odometry(s));
  }

  runtime::ComponentContext& ctx_;
  EstimatorNodeOptions options_;
  std::int64_t imu_publish_period_ns_;
  mutable std::mutex mutex_;
  std::unique_ptr<StateEstimator> estimator_;
  std::multimap<QueueKey, Input> queue_;
  // Each stream in order and no more than 10 s ahead of its last sample: one sample stamped
  // decades ahead, once taken, made every true one after it "not after the previous one" and the
  // estimator refused them all (found by mav fly --garbage). A longer outage re-anchors.
  runtime::StampOrder imu_order_{10'000'000'000}, range_order_{10'000'000'000}, image_order_{10'000'000'000};
  std::string checkpoint_path_;
  std::optional<StateCheckpoint> restore_;
  bool catching_up_ = true, replaying_ = false, checkpoint_warned_ = false;
  std::optional<std::chrono::steady_clock::time_point> catch_up_deadline_;
  std::chrono::steady_clock::time_point first_input_at_;
  std::int64_t last_checkpoint_t_ns_ = std::numeric_limits<std::int64_t>::min() / 2;
  std::array<std::int64_t, 3> oldest_ns_{std::numeric_limits<std::int64_t>::max(), std::numeric_limits<std::int64_t>::max(),
                                         std::numeric_limits<std::int64_t>::max()};  ///< IMU, range, frame
  std::array<std::int64_t, 3> newest_ns_{std::numeric_limits<std::int64_t>::min(), std::numeric_limits<std::int64_t>::min(),
                                         std::numeric_limits<std::int64_t>::min()};
  bool history_spans_checkpoint_ = false;
  std::int64_t replayed_up_to_ns_ = std::numeric_limits<std::int64_t>::min();
  std::int64_t last_imu_t_ns_ = std::numeric_limits<std::int64_t>::min();
  std::int64_t last_imu_publish_ns_ = std::numeric_limits<std::int64_t>::min() / 2;
  std::uint32_t seq_ = 0;
  std::atomic<std::uint64_t>& waiting_for_camera_info_;
  std::atomic<std::uint64_t>& reorder_dropped_;
  std::atomic<std::uint64_t>& estimator_rejected_;
  std::atomic<std::uint64_t>& frames_ignored_;
  std::atomic<std::uint64_t>& late_history_;
  runtime::Publisher<msg::VehicleStatePubSubType> state_pub_;
  runtime::Publisher<nav_msgs::msg::OdometryPubSubType> odom_pub_;
  runtime::Subscriber<sensor_msgs::msg::CameraInfoPubSubType> camera_info_;
  runtime::Subscriber<sensor_msgs::msg::ImuPubSubType> imu_;
  runtime::Subscriber<sensor_msgs::msg::RangePubSubType> range_;
  runtime::Subscriber<sensor_msgs::msg::ImagePubSubType> images_;
};

}  // namespace

}  // namespace mav::state_estimator

int main(int argc, char** argv) {
  mav::runtime::ComponentSpec spec;
  spec.name = "state_estimator";
  spec.summary =
      "mav_state_estimator: vehicle state from downward-camera KLT flow, gyro and laser altimeter (seed Sec. V-B)";
  spec.create = [](mav::runtime::ComponentContext& ctx) -> std::unique_ptr<mav::runtime::Component> {
    return std::make_unique<mav::state_estimator::EstimatorComponent>(ctx);
  };
  return mav::runtime::run_component(argc, argv, spec);
}
