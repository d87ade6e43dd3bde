// mav_direct_vo: the base station's perception (seed Sec. IV). Reads the front camera (the JPEG
// stream of the video link by default), its camera_info, the IMU (gyro rotation prior) and the
// vehicle's state (the metric displacement that scales the monocular VO); publishes the metric
// camera pose with its tracking status, a ROS 2 PoseStamped, and the keyframe's semi-dense
// inverse-depth map with its variance (the mapper's three hypotheses).
//
// Threads: DDS callbacks only copy inputs into small buffers; one worker runs the VO on the
// newest frame (older frames waiting behind a busy worker are dropped and counted: latency
// matters more than completeness for a vehicle in flight). In lockstep there is no worker: the
// callback that completes a frame's inputs runs the VO, before the tick is acknowledged.
#include <cmath>
#include <condition_variable>
#include <deque>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>

#include "geometry_msgsPubSubTypes.h"
#include "mav_msgconv/depth_map_conversions.hpp"
#include "mav_msgconv/sensor_conversions.hpp"
#include "mav_perceptionPubSubTypes.h"
#include "mav_runtime/component.hpp"
#include "mav_runtime/pubsub.hpp"
#include "mav_runtime/sharded_pubsub.hpp"
#include "mav_runtime/validators.hpp"
#include "mav_statePubSubTypes.h"
#include "sensor_msgsPubSubTypes.h"
#include "vo_node_options.hpp"

namespace mav::direct_vo {

namespace {

struct PendingFrame {
  std::int64_t t_ns = 0;
  cv::Mat image_u8;
};

/// A frame with the gyro samples and vehicle positions that arrived up to its processing.
struct FrameInputs {
  PendingFrame frame;
  std::vector<std::pair<std::int64_t, Eigen::Vector3d>> gyro, positions;
  std::vector<std::pair<std::int64_t, Eigen::Quaterniond>> attitudes;
};

msg::TrackingStatus to_status(const VoFrameResult& r) {
  switch (r.status) {
    case VoStatus::kInitialising: return msg::TRACKING_INITIALISING;
    case VoStatus::kLost: return msg::TRACKING_LOST;
    case VoStatus::kTracking: return r.usable_fraction < 0.2 ? msg::TRACKING_WEAK : msg::TRACKING_GOOD;
    case VoStatus::kRejected: break;
  }
  return msg::TRACKING_LOST;
}

void set_pose(const Eigen::Isometry3d& T, std::array<double, 3>& p, std::array<double, 4>& q_xyzw) {
  const Eigen::Quaterniond q(T.linear());
  p = {T.translation().x(), T.translation().y(), T.translation().z()};
  q_xyzw = {q.x(), q.y(), q.z(), q.w()};
}

class VoComponent final : public runtime::Component {
 public:
  explicit VoComponent(runtime::ComponentContext& ctx)
      : ctx_(ctx),
        options_(VoNodeOptions::from_config(ctx.config)),
        dropped_busy_(ctx.counters.get("frames.dropped_busy")),
        decode_failed_(ctx.counters.get("frames.decode_failed")),
        waiting_for_camera_info_(ctx.counters.get("frames.waiting_for_camera_info")),
        vo_rejected_(ctx.counters.get("frames.rejected_by_vo")),
        losses_(ctx.counters.get("tracking.losses")),
        gyro_refused_(ctx.counters.get("imu.refused_by_vo")),
        inputs_late_(ctx.counters.get("frames.gyro_or_state_late")) {}

  void start() override {
    auto& p = ctx_.participant;
    pose_pub_ = runtime::make_publisher<msg::VoPosePubSubType>(p, ctx_.topic(runtime::Stream::kVoPose), "state");
    pose_stamped_pub_ = runtime::make_publisher<geometry_msgs::msg::PoseStampedPubSubType>(
        p, ctx_.topic(runtime::Stream::kVoPoseStamped), "state");
    depth_pub_ = runtime::make_publisher<msg::DepthMapPubSubType>(p, ctx_.topic(runtime::Stream::kDepthMap), "bulk");
    camera_info_ = runtime::make_subscriber<sensor_msgs::msg::CameraInfoPubSubType>(
        p, ctx_.topic(runtime::Stream::kFrontCameraInfo), "latched",
        [this](const sensor_msgs::msg::CameraInfo& m, const runtime::ReceiveInfo&) { on_camera_info(m); },
        [](const sensor_msgs::msg::CameraInfo& m) { return runtime::check_camera_info(m); });
    imu_ = runtime::make_subscriber<sensor_msgs::msg::ImuPubSubType>(
        p, ctx_.topic(runtime::Stream::kImu), "sensor",
        [this](const sensor_msgs::msg::Imu& m, const runtime::ReceiveInfo&) {
          const msgconv::ImuReading r = msgconv::to_imu_reading(m);
          {
            std::lock_guard<std::mutex> lock(mutex_);
            gyro_.emplace_back(r.t_ns, r.gyro_radps);
            newest_gyro_ns_ = std::max(newest_gyro_ns_, r.t_ns);
            if (gyro_.size() > 4000) gyro_.pop_front();  // 20 s at 200 Hz without a frame: keep the newest
          }
          cv_.notify_one();
          if (ctx_.lockstep) process_when_ready();
        },
        [this](const sensor_msgs::msg::Imu& m) -> std::optional<std::string> {
          if (auto bad = runtime::check_imu(m)) return bad;
          return imu_order_.check(msgconv::stamp_ns(m.header().stamp()));
        });
    states_ = runtime::make_subscriber<msg::VehicleStatePubSubType>(
        p, ctx_.topic(runtime::Stream::kState), "state",
        [this](const msg::VehicleState& m, const runtime::ReceiveInfo&) {
          if (!m.valid()) return;
          {
            std::lock_guard<std::mutex> lock(mutex_);
            positions_.emplace_back(m.header().t_ns(),
                                    Eigen::Vector3d(m.pos_w_m()[0], m.pos_w_m()[1], m.pos_w_m()[2]));
            // The estimator's gravity-referenced attitude anchors every VO (re)initialisation.
            const auto& q = m.quat_w_b();  // (x, y, z, w); all zero from an estimator without one
            const Eigen::Quaterniond q_w_b(q[3], q[0], q[1], q[2]);
            if (std::abs(q_w_b.norm() - 1.0) < 1e-3) {
              attitudes_.emplace_back(m.header().t_ns(), q_w_b);
              if (attitudes_.size() > 4000) attitudes_.pop_front();
            }
            newest_position_ns_ = std::max(newest_position_ns_, m.header().t_ns());
            if (positions_.size() > 4000) positions_.pop_front();
          }
          cv_.notify_one();
          if (ctx_.lockstep) process_when_ready();
        },
        [this](const msg::VehicleState& m) -> std::optional<std::string> {
          if (m.vehicle_id() != ctx_.vehicle_id) return "state of vehicle '" + m.vehicle_id() + "'";
          for (const double v : m.pos_w_m()) {
            if (!std::isfinite(v)) return "non-finite position";
          }
          return state_order_.check(m.header().t_ns());
        });
    const auto on_jpeg = [this](const sensor_msgs::msg::CompressedImage& m, const runtime::ReceiveInfo&) {
      msgconv::ImageResult r = msgconv::decode_to_gray(m);
      if (!r.ok()) {
        ++decode_failed_;
        ctx_.log.warn() << "front frame not decoded: " << r.error;
        return;
      }
      offer(msgconv::stamp_ns(m.header().stamp()), std::move(r.image));
    };
    const auto check_jpeg = [](const sensor_msgs::msg::CompressedImage& m) { return runtime::check_compressed_image(m); };
    if (options_.input == "compressed") {
      compressed_ = runtime::make_subscriber<sensor_msgs::msg::CompressedImagePubSubType>(
          p, ctx_.topic(runtime::Stream::kFrontCompressed), "video", on_jpeg, check_jpeg);
    } else if (options_.input == "compressed_fec") {  // across a lossy radio: erasure-coded shards
      compressed_fec_ = runtime::make_sharded_subscriber<sensor_msgs::msg::CompressedImagePubSubType>(
          p, ctx_.topic(runtime::Stream::kFrontCompressed), "video_fec", on_jpeg, check_jpeg);
    } else {
      raw_ = runtime::make_subscriber<sensor_msgs::msg::ImagePubSubType>(
          p, ctx_.topic(runtime::Stream::kFrontImage), "sensor",
          [this](const sensor_msgs::msg::Image& m, const runtime::ReceiveInfo&) {
            msgconv::ImageResult r = msgconv::to_gray_or_float(m);
            if (!r.ok() || r.image.type() != CV_8UC1) {
              ++decode_failed_;
              return;
            }
            offer(msgconv::stamp_ns(m.header().stamp()), std::move(r.image));
          },
          [](const sensor_msgs::msg::Image& m) { return runtime::check_image(m); });
    }
    if (!ctx_.lockstep) worker_ = std::jthread([this](std::stop_token stop) { work(stop); });
  }

  void stop() override {
    worker_.request_stop();
    cv_.notify_all();
    worker_ = {};
    compressed_.reset();
    compressed_fec_.reset();
    raw_.reset();
    imu_.reset();
    states_.reset();
    camera_info_.reset();
  }

  runtime::Health health() const override {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!vo_) return {true, "waiting for the front camera's camera_info"};
    if (last_status_ == VoStatus::kLost) return {true, "tracking lost"};
    if (positions_seen_ == 0) return {true, "no vehicle state: no metric scale"};
    return {};
  }

 private:
  void on_camera_info(const sensor_msgs::msg::CameraInfo& m) {
    std::string error;
    const auto model = msgconv::to_camera_model(m, error);
    if (!model) {
      ctx_.log.warn() << "front camera_info refused: " << error;
      return;
    }
    DirectVoOptions o = options_.vo;
    o.camera.fx = model->fx_px;
    o.camera.fy = model->fy_px;
    o.camera.cx = model->cx_px;
    o.camera.cy = model->cy_px;
    o.camera.width = model->width_px;
    o.camera.height = model->height_px;
    o.distortion = {};
    if (model->has_distortion()) {
      o.distortion = {model->distortion[0], model->distortion[1], model->distortion[2], model->distortion[3]};
    }
    std::lock_guard<std::mutex> lock(vo_mutex_);
    const bool same = vo_ && o.camera.fx == camera_.fx && o.camera.fy == camera_.fy && o.camera.cx == camera_.cx &&
                      o.camera.cy == camera_.cy && o.camera.width == camera_.width && o.camera.height == camera_.height;
    if (same) return;
    try {
      auto vo = std::make_unique<DirectVo>(o);
      camera_ = o.camera;
      std::lock_guard<std::mutex> lock2(mutex_);
      vo_ = std::move(vo);
    } catch (const config::ConfigError& e) {
      ctx_.log.error() << "front camera_info gives an unusable camera: " << e.what();
      return;
    }
    ctx_.log.info() << "front camera " << o.camera.width << "x" << o.camera.height << ", fx " << o.camera.fx
                    << (model->has_distortion() ? " px, radial-tangential (undistorted)" : " px, pinhole")
                    << ", IMU prior " << (o.use_imu_prior ? "on" : "off") << ": VO (re)started";
  }

  void offer(std::int64_t t_ns, cv::Mat image) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!vo_) {
        ++waiting_for_camera_info_;
        return;
      }
      if (pending_) ++dropped_busy_;  // the worker has not taken the previous one: newest wins
      pending_ = PendingFrame{t_ns, std::move(image)};
    }
    cv_.notify_one();
    if (ctx_.lockstep) process_when_ready();
  }

  /// Under mutex_: the pending frame with every gyro sample and position buffered so far.
  FrameInputs take_pending() {
    FrameInputs in;
    if (newest_gyro_ns_ < pending_->t_ns || newest_position_ns_ < pending_->t_ns) ++inputs_late_;
    in.frame = std::move(*pending_);
    pending_.reset();
    in.gyro.assign(gyro_.begin(), gyro_.end());
    gyro_.clear();
    in.positions.assign(positions_.begin(), positions_.end());
    positions_seen_ += positions_.size();
    positions_.clear();
    in.attitudes.assign(attitudes_.begin(), attitudes_.end());
    attitudes_.clear();
    return in;
  }

  /// Lockstep: runs the VO on the pending frame once the gyro and the state reached its stamp,
  /// or input_wait_ms of simulated time passed: the same inputs on any machine.
  void process_when_ready() {
    std::optional<FrameInputs> in;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!pending_) return;
      const std::int64_t t_frame = pending_->t_ns;
      const bool ready = newest_gyro_ns_ >= t_frame && newest_position_ns_ >= t_frame;
      const bool waited = ctx_.clock.now_ns() - t_frame >= static_cast<std::int64_t>(options_.input_wait_ms) * 1'000'000;
      if (!ready && !waited) return;
      in = take_pending();
    }
    process(*in);
  }

  void work(std::stop_token stop) {
    while (!stop.stop_requested()) {
      FrameInputs in;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        cv_.wait(lock, [&] { return stop.stop_requested() || pending_.has_value(); });
        if (stop.stop_requested()) break;
        // The gyro and the vehicle state of the frame's interval travel on other topics and may
        // arrive a little after it: wait (briefly) until both have reached the frame's stamp, so
        // the rotation prior and the metric displacement are interpolated, never extrapolated.
        const std::int64_t t_frame = pending_->t_ns;
        cv_.wait_for(lock, std::chrono::milliseconds(options_.input_wait_ms), [&] {
          return stop.stop_requested() || (newest_gyro_ns_ >= t_frame && newest_position_ns_ >= t_frame);
        });
        if (stop.stop_requested()) break;
        in = take_pending();
      }
      process(in);
    }
  }

  void process(const FrameInputs& in) {
    const PendingFrame& frame = in.frame;
    std::lock_guard<std::mutex> vo_lock(vo_mutex_);
    DirectVo& vo = *vo_;
    for (const auto& [t, w] : in.gyro) {
      if (!vo.add_gyro(t, w)) ++gyro_refused_;
    }
    for (const auto& [t, p] : in.positions) vo.add_metric_position(t, p);
    for (const auto& [t, q] : in.attitudes) vo.add_attitude(t, q);
    const VoFrameResult r = vo.process_frame(frame.t_ns, frame.image_u8);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      last_status_ = r.status;
    }
    if (r.status == VoStatus::kRejected) {
      ++vo_rejected_;
      ctx_.log.warn() << "front frame refused by the VO: " << frame_rejection_name(r.rejection);
      return;
    }
    if (r.status == VoStatus::kLost && previous_status_ != VoStatus::kLost) {
      ++losses_;
      ctx_.log.warn() << "tracking lost at t = " << 1e-9 * static_cast<double>(frame.t_ns) << " s ("
                      << track_status_name(r.tracking.status) << ")";
    }
    previous_status_ = r.status;
    if (vo.has_keyframe() && vo.keyframe_id() != keyframe_id_seen_) {
      // A new keyframe is made from the frame just processed: its pose is at this stamp.
      keyframe_id_seen_ = vo.keyframe_id();
      keyframe_t_ns_ = frame.t_ns;
    }
    publish_pose(r);
    // A rate limiter on a schedule, not on the time since the last map: frame stamps sit on the
    // simulator's 5 ms grid (a 15 Hz camera's frames are 65 or 70 ms apart), and "1/rate since
    // the last one" skipped every 65 ms frame (15 Hz configured, 10 Hz came) and can only give
    // the camera rate divided by an integer. Due a tenth of a period early; the schedule
    // advances by one period per map and never lags the frame by more than half a period (no
    // burst after a gap).
    const auto period_ns = static_cast<std::int64_t>(1e9 / options_.depth_rate_hz);
    const bool depth_due = r.is_new_keyframe || frame.t_ns >= next_depth_due_ns_ - period_ns / 10;
    if (vo.has_keyframe() && depth_due && r.status != VoStatus::kLost) {
      next_depth_due_ns_ = std::max(next_depth_due_ns_ + period_ns, frame.t_ns + period_ns / 2);
      publish_depth(vo, r);
    }
  }

  void publish_pose(const VoFrameResult& r) {
    msg::VoPose m;
    m.vehicle_id(ctx_.vehicle_id);
    m.header().t_ns(r.t_ns);
    m.header().seq(pose_seq_++);
    m.header().frame_id("world");
    set_pose(r.T_world_cam, m.pos_w_m(), m.quat_w_c());
    m.keyframe_id(static_cast<std::uint32_t>(r.keyframe_id));
    m.status(to_status(r));
    m.usable_pixel_fraction(static_cast<float>(r.usable_fraction));
    m.mean_residual(static_cast<float>(r.residual_rms));
    m.scale_m_per_unit(static_cast<float>(r.scale));
    m.imu_prior_used(r.imu_prior_used);
    pose_pub_.publish(m);
    geometry_msgs::msg::PoseStamped ps;
    ps.header().stamp().sec(static_cast<std::int32_t>(r.t_ns / 1'000'000'000));
    ps.header().stamp().nanosec(static_cast<std::uint32_t>(r.t_ns % 1'000'000'000));
    ps.header().frame_id("world");
    ps.pose().position().x(m.pos_w_m()[0]);
    ps.pose().position().y(m.pos_w_m()[1]);
    ps.pose().position().z(m.pos_w_m()[2]);
    ps.pose().orientation().x(m.quat_w_c()[0]);
    ps.pose().orientation().y(m.quat_w_c()[1]);
    ps.pose().orientation().z(m.quat_w_c()[2]);
    ps.pose().orientation().w(m.quat_w_c()[3]);
    pose_stamped_pub_.publish(ps);
  }

  void publish_depth(const DirectVo& vo, const VoFrameResult& r) {
    const cv::Mat inv = vo.keyframe_inv_depth_per_m(), var = vo.keyframe_inv_depth_var();
    const PinholeIntrinsics& cam = vo.camera();
    msg::DepthMap m;
    m.vehicle_id(ctx_.vehicle_id);
    m.header().t_ns(r.t_ns);
    m.header().seq(depth_seq_++);
    m.header().frame_id("cam_front");
    m.keyframe_id(static_cast<std::uint32_t>(vo.keyframe_id()));
    m.keyframe_t_ns(keyframe_t_ns_);
    m.fx_px(cam.fx);
    m.fy_px(cam.fy);
    m.cx_px(cam.cx);
    m.cy_px(cam.cy);
    set_pose(vo.T_world_keyframe(), m.keyframe_pos_w_m(), m.keyframe_quat_w_c());
    m.scale_m_per_unit(static_cast<float>(r.scale));
    msgconv::set_depth_pixels(m, inv, var);  // the pixels with an estimate only (semi-dense)
    depth_pub_.publish(m);
  }

  runtime::ComponentContext& ctx_;
  VoNodeOptions options_;
  mutable std::mutex mutex_;  // inputs and pending frame
  std::mutex vo_mutex_;       // the VO itself (worker, camera_info)
  std::condition_variable cv_;
  std::unique_ptr<DirectVo> vo_;
  PinholeIntrinsics camera_;
  std::optional<PendingFrame> pending_;
  std::deque<std::pair<std::int64_t, Eigen::Vector3d>> gyro_, positions_;
  std::deque<std::pair<std::int64_t, Eigen::Quaterniond>> attitudes_;
  std::uint64_t positions_seen_ = 0;
  std::int64_t newest_gyro_ns_ = std::numeric_limits<std::int64_t>::min();
  std::int64_t newest_position_ns_ = std::numeric_limits<std::int64_t>::min();
  VoStatus last_status_ = VoStatus::kInitialising, previous_status_ = VoStatus::kInitialising;
  std::int64_t next_depth_due_ns_ = std::numeric_limits<std::int64_t>::min() / 2;
  std::uint32_t pose_seq_ = 0, depth_seq_ = 0;
  std::uint64_t keyframe_id_seen_ = 0;
  std::int64_t keyframe_t_ns_ = 0;
  std::atomic<std::uint64_t>& dropped_busy_;
  std::atomic<std::uint64_t>& decode_failed_;
  std::atomic<std::uint64_t>& waiting_for_camera_info_;
  std::atomic<std::uint64_t>& vo_rejected_;
  std::atomic<std::uint64_t>& losses_;
  std::atomic<std::uint64_t>& gyro_refused_;
  // In order, no more than 10 s ahead: a stamp decades ahead, once taken, would make every true
  // sample "late" (mav fly --garbage). The state comes twice per instant (camera and IMU update).
  runtime::StampOrder imu_order_{10'000'000'000};
  runtime::StampOrder state_order_{10'000'000'000, 20, runtime::StampOrder::Repeat::kAccept};
  std::atomic<std::uint64_t>& inputs_late_;
  runtime::Publisher<msg::VoPosePubSubType> pose_pub_;
  runtime::Publisher<geometry_msgs::msg::PoseStampedPubSubType> pose_stamped_pub_;
  runtime::Publisher<msg::DepthMapPubSubType> depth_pub_;
  runtime::Subscriber<sensor_msgs::msg::CameraInfoPubSubType> camera_info_;
  runtime::Subscriber<sensor_msgs::msg::ImuPubSubType> imu_;
  runtime::Subscriber<msg::VehicleStatePubSubType> states_;
  runtime::Subscriber<sensor_msgs::msg::CompressedImagePubSubType> compressed_;
  runtime::ShardedSubscriber<sensor_msgs::msg::CompressedImagePubSubType> compressed_fec_;
  runtime::Subscriber<sensor_msgs::msg::ImagePubSubType> raw_;
  std::jthread worker_;
};

}  // namespace

}  // namespace mav::direct_vo

int main(int argc, char** argv) {
  mav::runtime::ComponentSpec spec;
  spec.name = "direct_vo";
  spec.summary =
      "mav_direct_vo: semi-dense direct VO with gyro rotation prior and metric scale; pose, status and depth maps "
      "(seed Sec. IV)";
  spec.create = [](mav::runtime::ComponentContext& ctx) -> std::unique_ptr<mav::runtime::Component> {
    return std::make_unique<mav::direct_vo::VoComponent>(ctx);
  };
  return mav::runtime::run_component(argc, argv, spec);
}
