// The sensors component's dataset backend: plays an EuRoC ASL folder (camera + IMU) or a TUM
// RGB-D folder (camera) onto the same topics at the recorded rate (or scaled, or as fast as possible).
#include "backends.hpp"

#include <algorithm>
#include <atomic>
#include <thread>

#include "mav_runtime/pubsub.hpp"
#include "mav_sensors/tum_dataset.hpp"
#include "ros_conversions.hpp"
#include "sensor_msgsPubSubTypes.h"

namespace mav::sensors {

namespace {

class EurocBackend final : public runtime::Component {
 public:
  EurocBackend(runtime::ComponentContext& ctx, SensorsOptions options)
      : ctx_(ctx), options_(std::move(options)) {
    if (options_.dataset_dir.empty()) {
      throw config::ConfigError(ctx.config.file().empty() ? "command line" : ctx.config.file(), "dataset",
                                "an EuRoC folder (holding mav0/) in the config or --dataset");
    }
    if (is_tum_folder(options_.dataset_dir)) {
      // A TUM RGB-D folder: camera only (TUM has no gyro), its calibration from camera.yaml or
      // the published freiburg defaults.
      tum_.emplace(TumDataset::open(options_.dataset_dir));
      camera_info_ = to_camera_info(tum_->camera(), options_.camera_frame_id);
    } else {
      dataset_.emplace(EurocDataset::open(options_.dataset_dir, options_.reader));
      camera_info_ = to_camera_info(dataset_->camera(), options_.camera_frame_id);
    }
    frames_played_ = &ctx.counters.get("frames.played");
    imu_played_ = &ctx.counters.get("imu.played");
  }

  void start() override {
    image_pub_ = runtime::make_publisher<sensor_msgs::msg::ImagePubSubType>(
        ctx_.participant, ctx_.topic(runtime::Stream::kFrontImage), "sensor");
    info_pub_ = runtime::make_publisher<sensor_msgs::msg::CameraInfoPubSubType>(
        ctx_.participant, ctx_.topic(runtime::Stream::kFrontCameraInfo), "latched");
    imu_pub_ = runtime::make_publisher<sensor_msgs::msg::ImuPubSubType>(ctx_.participant,
                                                                         ctx_.topic(runtime::Stream::kImu), "imu_history");
    const auto& frames = tum_ ? tum_->frames() : dataset_->frames();
    const std::size_t imu_count = tum_ ? 0 : dataset_->imu().size();
    ctx_.log.info() << "playing " << (tum_ ? "TUM RGB-D " : "EuRoC ") << options_.dataset_dir << ": " << frames.size()
                    << " frames, " << imu_count << " IMU samples, rate " << options_.player.rate
                    << (options_.player.loop ? ", looping" : "");
    if (tum_) {
      player_.emplace(tum_->frames(), std::vector<ImuSample>{}, options_.player);
    } else {
      player_.emplace(*dataset_, options_.player);
    }
    worker_ = std::jthread([this](std::stop_token stop) { play(stop); });
  }

  void stop() override {
    if (player_) player_->request_stop();
    worker_ = {};
  }

  bool finished() const override { return finished_.load(); }

  runtime::Health health() const override {
    if (failed_.load()) return {true, "playback failed: see log"};
    return {};
  }

 private:
  void play(std::stop_token stop) {
    if (options_.wait_for_subscribers > 0) {
      const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(options_.wait_timeout_s);
      const auto matched = [&] { return std::min(image_pub_.matched_subscribers(), imu_pub_.matched_subscribers()); };
      while (matched() < static_cast<std::size_t>(options_.wait_for_subscribers) &&
             std::chrono::steady_clock::now() < deadline && !stop.stop_requested()) {
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
      }
      if (matched() < static_cast<std::size_t>(options_.wait_for_subscribers)) {
        ctx_.log.warn() << "starting playback with " << matched() << " of " << options_.wait_for_subscribers
                        << " camera/IMU subscribers";
      }
    }
    auto last_progress = std::chrono::steady_clock::now();
    try {
      player_->run(
          [&](const PlaybackEvent& e) {
            const std::int64_t t_ns = options_.stamp == "wall" ? ctx_.clock.now_ns() : e.t_stamp_ns;
            if (e.is_frame()) {
              publish_frame(std::get<FrameRecord>(e.reading), t_ns);
            } else {
              publish_imu(std::get<ImuSample>(e.reading), t_ns);
            }
            if (std::chrono::steady_clock::now() - last_progress >
                std::chrono::duration<double>(options_.progress_period_s)) {
              last_progress = std::chrono::steady_clock::now();
              const auto p = player_->progress();
              ctx_.log.info() << "playback " << static_cast<int>(100 * p.fraction) << "% of pass "
                              << p.loops_completed + 1 << ": " << frames_played_->load() << " frames, "
                              << imu_played_->load() << " IMU samples";
            }
          },
          stop);
      ctx_.log.info() << "playback done: " << frames_played_->load() << " frames, " << imu_played_->load()
                      << " IMU samples";
    } catch (const std::exception& e) {
      failed_ = true;
      ctx_.log.error() << "playback stopped: " << e.what();
    }
    finished_ = true;
  }

  void publish_frame(const FrameRecord& frame, std::int64_t t_ns) {
    const sensor_msgs::msg::Image msg = to_image_msg(load_frame_image(frame), t_ns, options_.camera_frame_id);
    camera_info_.header().stamp(msg.header().stamp());
    info_pub_.publish(camera_info_);
    image_pub_.publish(msg);
    frames_played_->fetch_add(1);
  }

  void publish_imu(const ImuSample& s, std::int64_t t_ns) {
    double gyro_variance = 0.0, accel_variance = 0.0;
    if (const auto& cal = dataset_ ? dataset_->imu_calibration() : std::optional<ImuCalibration>{}) {
      // White-noise variance per sample: density^2 * rate (EuRoC gives continuous-time densities).
      gyro_variance = cal->gyro_noise_density_radps_rthz * cal->gyro_noise_density_radps_rthz * cal->rate_hz;
      accel_variance = cal->accel_noise_density_mps2_rthz * cal->accel_noise_density_mps2_rthz * cal->rate_hz;
    }
    imu_pub_.publish(to_imu_msg(s, t_ns, options_.imu_frame_id, gyro_variance, accel_variance));
    imu_played_->fetch_add(1);
  }

  runtime::ComponentContext& ctx_;
  SensorsOptions options_;
  std::optional<EurocDataset> dataset_;
  std::optional<TumDataset> tum_;
  std::optional<EurocPlayer> player_;
  sensor_msgs::msg::CameraInfo camera_info_;
  runtime::Publisher<sensor_msgs::msg::ImagePubSubType> image_pub_;
  runtime::Publisher<sensor_msgs::msg::CameraInfoPubSubType> info_pub_;
  runtime::Publisher<sensor_msgs::msg::ImuPubSubType> imu_pub_;
  std::atomic<std::uint64_t>* frames_played_ = nullptr;
  std::atomic<std::uint64_t>* imu_played_ = nullptr;
  std::atomic<bool> finished_{false};
  std::atomic<bool> failed_{false};
  std::jthread worker_;
};

}  // namespace

std::unique_ptr<runtime::Component> make_euroc_backend(runtime::ComponentContext& ctx, SensorsOptions options) {
  return std::make_unique<EurocBackend>(ctx, std::move(options));
}

}  // namespace mav::sensors
