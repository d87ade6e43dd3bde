// The sensors component's live-camera backend: a webcam (or a video file / image sequence)
// through OpenCV VideoCapture, published as the front camera (raw mono8, JPEG, camera_info with
// the configured calibration). Files and sequences are paced at the configured rate.
#include <atomic>
#include <thread>

#include "backends.hpp"
#include "video_publisher.hpp"
#include "mav_runtime/pubsub.hpp"
#include "mav_sensors/live_camera.hpp"
#include "ros_conversions.hpp"
#include "sensor_msgsPubSubTypes.h"

namespace mav::sensors {

namespace {

class CameraBackend final : public runtime::Component {
 public:
  CameraBackend(runtime::ComponentContext& ctx, SensorsOptions options)
      : ctx_(ctx),
        options_(std::move(options)),
        camera_(options_.camera, ctx.config.file()),
        info_(to_camera_info(options_.camera.intrinsics, options_.camera_frame_id)) {
    frames_ = &ctx.counters.get("frames.front");
    ctx_.log.info() << "live camera " << options_.camera.source << " at " << options_.camera.width_px << "x"
                    << options_.camera.height_px << ", " << options_.camera.rate_hz << " Hz";
  }

  void start() override {
    using runtime::Stream;
    image_pub_ = runtime::make_publisher<sensor_msgs::msg::ImagePubSubType>(ctx_.participant, ctx_.topic(Stream::kFrontImage), "sensor");
    info_pub_ = runtime::make_publisher<sensor_msgs::msg::CameraInfoPubSubType>(ctx_.participant, ctx_.topic(Stream::kFrontCameraInfo), "latched");
    if (options_.jpeg_quality > 0) {
      jpeg_pub_ = VideoPublisher(ctx_.participant, ctx_.topic(Stream::kFrontCompressed), options_.video_fec, options_.fec);
    }
    worker_ = std::jthread([this](std::stop_token stop) { run(stop); });
  }

  void stop() override { worker_ = {}; }
  bool finished() const override { return finished_.load(); }

 private:
  void run(std::stop_token stop) {
    const auto period = std::chrono::duration<double>(1.0 / options_.camera.rate_hz);
    auto next = std::chrono::steady_clock::now();
    while (!stop.stop_requested()) {
      auto frame = camera_.grab();
      if (!frame) {
        ctx_.log.info() << "camera: end of " << options_.camera.source << " after " << frames_->load() << " frames";
        break;
      }
      info_.header().stamp(to_stamp(frame->t_ns));
      info_pub_.publish(info_);
      image_pub_.publish(to_image_msg(frame->image_u8, frame->t_ns, options_.camera_frame_id));
      if (jpeg_pub_) jpeg_pub_.publish(to_jpeg_msg(frame->image_u8, frame->t_ns, options_.camera_frame_id, options_.jpeg_quality));
      frames_->fetch_add(1);
      if (!camera_.is_device()) {
        next += std::chrono::duration_cast<std::chrono::steady_clock::duration>(period);
        std::this_thread::sleep_until(next);
      }
    }
    finished_ = true;
  }

  runtime::ComponentContext& ctx_;
  SensorsOptions options_;
  LiveCamera camera_;
  sensor_msgs::msg::CameraInfo info_;
  runtime::Publisher<sensor_msgs::msg::ImagePubSubType> image_pub_;
  runtime::Publisher<sensor_msgs::msg::CameraInfoPubSubType> info_pub_;
  VideoPublisher jpeg_pub_;
  std::atomic<std::uint64_t>* frames_ = nullptr;
  std::atomic<bool> finished_{false};
  std::jthread worker_;
};

}  // namespace

std::unique_ptr<runtime::Component> make_camera_backend(runtime::ComponentContext& ctx, SensorsOptions options) {
  return std::make_unique<CameraBackend>(ctx, std::move(options));
}

}  // namespace mav::sensors
