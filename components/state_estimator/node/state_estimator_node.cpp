// mav_state_estimator: the vehicle's state from the downward camera, IMU and laser altimeter
// (seed Sec. V-B). Publishes the vehicle state at the camera rate and IMU-propagated in between
// (>= 100 Hz, for the controller), and nav_msgs/Odometry for ROS 2 tools. The three input topics
// are merged into one time order (the estimator's requirement) by a small reorder queue paced by
// the IMU; every refused input is counted and logged, and the node keeps running.
#include <cmath>
#include <map>
#include <memory>
#include <mutex>
#include <variant>

#include "estimator_node_options.hpp"
#include "mav_msgconv/sensor_conversions.hpp"
#include "mav_runtime/component.hpp"
#include "mav_runtime/pubsub.hpp"
#include "mav_runtime/validators.hpp"
#include "mav_state_estimator/state_estimator.hpp"
#include "mav_statePubSubTypes.h"
#include "nav_msgsPubSubTypes.h"
#include "sensor_msgsPubSubTypes.h"

namespace mav::state_estimator {

namespace {

using Input = std::variant<RangeInput, FrameInput>;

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
        frames_ignored_(ctx.counters.get("frames.ignored")) {
    options_.estimator.validate();
  }

  void start() override {
    auto& p = ctx_.participant;
    state_pub_ = runtime::make_publisher<msg::VehicleStatePubSubType>(p, ctx_.topic(runtime::Stream::kState), "state");
    if (options_.publish_odometry) {
      odom_pub_ = runtime::make_publisher<nav_msgs::msg::OdometryPubSubType>(p, ctx_.topic(runtime::Stream::kOdometry),
                                                                             "state");
    }
    camera_info_ = runtime::make_subscriber<sensor_msgs::msg::CameraInfoPubSubType>(
        p, ctx_.topic(runtime::Stream::kDownCameraInfo), "latched",
        [this](const sensor_msgs::msg::CameraInfo& m, const runtime::ReceiveInfo&) { on_camera_info(m); },
        [](const sensor_msgs::msg::CameraInfo& m) { return runtime::check_camera_info(m); });
    imu_ = runtime::make_subscriber<sensor_msgs::msg::ImuPubSubType>(
        p, ctx_.topic(runtime::Stream::kImu), "sensor",
        [this](const sensor_msgs::msg::Imu& m, const runtime::ReceiveInfo&) { on_imu(msgconv::to_imu_reading(m)); },
        [](const sensor_msgs::msg::Imu& m) { return runtime::check_imu(m); });
    range_ = runtime::make_subscriber<sensor_msgs::msg::RangePubSubType>(
        p, ctx_.topic(runtime::Stream::kRange), "sensor",
        [this](const sensor_msgs::msg::Range& m, const runtime::ReceiveInfo&) {
          const msgconv::RangeReading r = msgconv::to_range_reading(m);
          enqueue(r.t_ns, RangeInput{r.t_ns, r.range_m});
        },
        [](const sensor_msgs::msg::Range& m) { return runtime::check_range(m); });
    images_ = runtime::make_subscriber<sensor_msgs::msg::ImagePubSubType>(
        p, ctx_.topic(runtime::Stream::kDownImage), "sensor",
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
        [](const sensor_msgs::msg::Image& m) { return runtime::check_image(m); });
  }

  void stop() override {
    images_.reset();
    range_.reset();
    imu_.reset();
    camera_info_.reset();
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
    ctx_.log.info() << "down camera " << cam.width_px << "x" << cam.height_px << ", fx " << cam.fx_px
                    << " px: estimator (re)started";
  }

  void on_imu(const msgconv::ImuReading& r) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!estimator_) {
      ++waiting_for_camera_info_;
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
    queue_.emplace(t_ns, std::move(input));
    if (queue_.size() > options_.reorder_capacity) {
      queue_.erase(queue_.begin());  // the IMU has stopped: keep the newest
      ++reorder_dropped_;
    }
    drain(last_imu_t_ns_);
  }

  /// Feeds every waiting input the IMU has reached, in stamp order (IMU first at equal stamps).
  void drain(std::int64_t up_to_ns) {
    while (!queue_.empty() && queue_.begin()->first <= up_to_ns) {
      Input input = std::move(queue_.begin()->second);
      queue_.erase(queue_.begin());
      if (auto* range = std::get_if<RangeInput>(&input)) {
        note(estimator_->on_range(*range), "range");
      } else {
        const InputResult result = estimator_->on_frame(std::get<FrameInput>(input));
        note(result, "frame");
        if (result.status == InputStatus::kIgnored) ++frames_ignored_;
        if (result.state) publish(*result.state);
      }
    }
  }

  void note(const InputResult& result, const char* stream) {
    if (result.status != InputStatus::kRejected) return;
    ++estimator_rejected_;
    ctx_.log.warn() << stream << " input refused by the estimator: " << result.reason;
  }

  void publish(const VehicleStateEstimate& s) {
    state_pub_.publish(to_msg(s, ctx_.vehicle_id, seq_++));
    if (options_.publish_odometry && s.source == StateSource::kCameraUpdate) odom_pub_.publish(to_odometry(s));
  }

  runtime::ComponentContext& ctx_;
  EstimatorNodeOptions options_;
  std::int64_t imu_publish_period_ns_;
  mutable std::mutex mutex_;
  std::unique_ptr<StateEstimator> estimator_;
  std::multimap<std::int64_t, Input> queue_;
  std::int64_t last_imu_t_ns_ = std::numeric_limits<std::int64_t>::min();
  std::int64_t last_imu_publish_ns_ = std::numeric_limits<std::int64_t>::min() / 2;
  std::uint32_t seq_ = 0;
  std::atomic<std::uint64_t>& waiting_for_camera_info_;
  std::atomic<std::uint64_t>& reorder_dropped_;
  std::atomic<std::uint64_t>& estimator_rejected_;
  std::atomic<std::uint64_t>& frames_ignored_;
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
