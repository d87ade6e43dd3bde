// The sensors component's simulator backend: the vehicle's sensors as models fed by the
// simulator's ground truth. For every truth sample it publishes what falls due (IMU 200 Hz,
// range 20 Hz, front camera 15 Hz raw + JPEG + camera_info, down camera 50 Hz, true depth of
// each front frame on the sim-only depth topic). In lockstep the runtime hands it each truth
// sample at its tick and acknowledges the tick (mav_runtime/lockstep.hpp).
#include <atomic>
#include <cmath>
#include <mutex>

#include "backends.hpp"
#include "video_publisher.hpp"
#include "mav_runtime/pubsub.hpp"
#include "mav_runtime/validators.hpp"
#include "mav_simPubSubTypes.h"
#include "ros_conversions.hpp"
#include "sensor_msgsPubSubTypes.h"

namespace mav::sensors {

namespace {

template <class Array>
bool all_finite(const Array& a) {
  for (double v : a) {
    if (!std::isfinite(v)) return false;
  }
  return true;
}

VehicleTruth to_truth(const msg::GroundTruth& gt) {
  VehicleTruth t;
  t.t_ns = gt.header().t_ns();
  t.p_world_m = {gt.pos_w_m()[0], gt.pos_w_m()[1], gt.pos_w_m()[2]};
  t.q_world_body = Eigen::Quaterniond(gt.quat_w_b()[3], gt.quat_w_b()[0], gt.quat_w_b()[1], gt.quat_w_b()[2]).normalized();
  t.omega_body_radps = {gt.rate_b_radps()[0], gt.rate_b_radps()[1], gt.rate_b_radps()[2]};
  t.accel_world_mps2 = {gt.accel_w_mps2()[0], gt.accel_w_mps2()[1], gt.accel_w_mps2()[2]};
  return t;
}

class SimBackend final : public runtime::Component {
 public:
  SimBackend(runtime::ComponentContext& ctx, SensorsOptions options)
      : ctx_(ctx),
        options_(std::move(options)),
        forest_(world::generate_forest(options_.world)),
        suite_(options_.sim, forest_),
        front_info_(to_camera_info(options_.sim.front.intrinsics, options_.camera_frame_id)),
        down_info_(to_camera_info(options_.sim.down.intrinsics, options_.down_camera_frame_id)) {
    const auto& imu = options_.sim.imu;
    gyro_variance_ = imu.gyro_noise_sigma_radps() * imu.gyro_noise_sigma_radps();
    accel_variance_ = imu.accel_noise_sigma_mps2() * imu.accel_noise_sigma_mps2();
    frames_ = &ctx.counters.get("frames.front");
    down_frames_ = &ctx.counters.get("frames.down");
    ctx_.log.info() << "sim sensors over " << forest_.trees().size() << " trees: front " << options_.sim.front.intrinsics.width_px
                    << "x" << options_.sim.front.intrinsics.height_px << " @ " << options_.sim.front.rate_hz
                    << " Hz, down " << options_.sim.down.intrinsics.width_px << "x"
                    << options_.sim.down.intrinsics.height_px << " @ " << options_.sim.down.rate_hz << " Hz, IMU @ "
                    << options_.sim.imu.rate_hz << " Hz, range @ " << options_.sim.range.rate_hz << " Hz"
                    << (ctx_.lockstep ? ", lockstep" : "");
  }

  void start() override {
    using runtime::Stream;
    auto& p = ctx_.participant;
    image_pub_ = runtime::make_publisher<sensor_msgs::msg::ImagePubSubType>(p, ctx_.topic(Stream::kFrontImage), "sensor");
    if (options_.jpeg_quality > 0) {
      jpeg_pub_ = VideoPublisher(p, ctx_.topic(Stream::kFrontCompressed), options_.video_fec, options_.fec);
    }
    info_pub_ = runtime::make_publisher<sensor_msgs::msg::CameraInfoPubSubType>(p, ctx_.topic(Stream::kFrontCameraInfo), "latched");
    down_pub_ = runtime::make_publisher<sensor_msgs::msg::ImagePubSubType>(p, ctx_.topic(Stream::kDownImage), "sensor_history");
    down_info_pub_ = runtime::make_publisher<sensor_msgs::msg::CameraInfoPubSubType>(p, ctx_.topic(Stream::kDownCameraInfo), "latched");
    depth_pub_ = runtime::make_publisher<sensor_msgs::msg::ImagePubSubType>(p, ctx_.topic(Stream::kTrueDepth), "bulk");
    imu_pub_ = runtime::make_publisher<sensor_msgs::msg::ImuPubSubType>(p, ctx_.topic(Stream::kImu), "imu_history");
    range_pub_ = runtime::make_publisher<sensor_msgs::msg::RangePubSubType>(p, ctx_.topic(Stream::kRange), "sensor_history");
    truth_sub_ = runtime::make_subscriber<msg::GroundTruthPubSubType>(
        p, ctx_.topic(Stream::kGroundTruth), "truth",
        [this](const msg::GroundTruth& gt, const runtime::ReceiveInfo&) { on_truth(gt); },
        [this](const msg::GroundTruth& gt) -> std::optional<std::string> {
          if (gt.vehicle_id() != ctx_.vehicle_id) return "truth of vehicle '" + gt.vehicle_id() + "'";
          if (!all_finite(gt.pos_w_m()) || !all_finite(gt.quat_w_b()) || !all_finite(gt.rate_b_radps()) ||
              !all_finite(gt.accel_w_mps2())) {
            return "non-finite ground truth";
          }
          // In order, no more than a second ahead: a sample decades ahead, once taken, made every
          // true one after it "old" and the sensors went silent (found by mav fly --garbage).
          return truth_order_.check(gt.header().t_ns());
        });
  }

  void stop() override { truth_sub_.reset(); }

 private:
  void on_truth(const msg::GroundTruth& gt) {
    std::lock_guard<std::mutex> lock(mutex_);
    // Each time once and in order (truth_order_, in the validator: a sample can arrive twice, from
    // a restarted simulator or a best-effort repeat).
    last_t_ns_ = gt.header().t_ns();
    publish(suite_.on_truth(to_truth(gt)));
  }

  void publish(const SimSensorOutputs& out) {
    if (out.imu) imu_pub_.publish(to_imu_msg(*out.imu, out.imu->t_ns, options_.imu_frame_id, gyro_variance_, accel_variance_));
    if (out.range) {
      sensor_msgs::msg::Range r;
      r.header().stamp(to_stamp(last_t_ns_));
      r.header().frame_id(options_.range_frame_id);
      r.radiation_type(1);  // infrared: a laser ranger
      r.field_of_view(0.05f);
      r.min_range(static_cast<float>(options_.sim.range.min_range_m));
      r.max_range(static_cast<float>(options_.sim.range.max_range_m));
      r.range(static_cast<float>(out.range->range_m));
      range_pub_.publish(r);
    }
    for (const auto& f : out.frames) {
      if (f.camera == "front") {
        front_info_.header().stamp(to_stamp(f.t_ns));
        info_pub_.publish(front_info_);
        // The JPEG first: it is what the VO tracks, the first link of the perception chain; the
        // raw image (viewers, the monitor) and the true depth (oracle, reports) can wait.
        if (jpeg_pub_) jpeg_pub_.publish(to_jpeg_msg(f.image_u8, f.t_ns, options_.camera_frame_id, options_.jpeg_quality));
        image_pub_.publish(to_image_msg(f.image_u8, f.t_ns, options_.camera_frame_id));
        if (!f.depth_m.empty()) depth_pub_.publish(to_depth_mm_msg(f.depth_m, f.t_ns, options_.camera_frame_id));
        frames_->fetch_add(1);
      } else {
        down_info_.header().stamp(to_stamp(f.t_ns));
        down_info_pub_.publish(down_info_);
        down_pub_.publish(to_image_msg(f.image_u8, f.t_ns, options_.down_camera_frame_id));
        down_frames_->fetch_add(1);
      }
    }
  }

  runtime::ComponentContext& ctx_;
  SensorsOptions options_;
  world::Forest forest_;
  std::mutex mutex_;
  SimSensorSuite suite_;
  sensor_msgs::msg::CameraInfo front_info_;
  sensor_msgs::msg::CameraInfo down_info_;
  double gyro_variance_ = 0.0;
  double accel_variance_ = 0.0;
  std::int64_t last_t_ns_ = -1;
  runtime::StampOrder truth_order_{1'000'000'000};  // max 1 s ahead of the last truth
  std::atomic<std::uint64_t>* frames_ = nullptr;
  std::atomic<std::uint64_t>* down_frames_ = nullptr;
  runtime::Publisher<sensor_msgs::msg::ImagePubSubType> image_pub_, down_pub_, depth_pub_;
  VideoPublisher jpeg_pub_;
  runtime::Publisher<sensor_msgs::msg::CameraInfoPubSubType> info_pub_, down_info_pub_;
  runtime::Publisher<sensor_msgs::msg::ImuPubSubType> imu_pub_;
  runtime::Publisher<sensor_msgs::msg::RangePubSubType> range_pub_;
  runtime::Subscriber<msg::GroundTruthPubSubType> truth_sub_;
};

}  // namespace

std::unique_ptr<runtime::Component> make_sim_backend(runtime::ComponentContext& ctx, SensorsOptions options) {
  return std::make_unique<SimBackend>(ctx, std::move(options));
}

}  // namespace mav::sensors
