// Export writer for the TUM RGB-D layout (Sturm et al. 2012), the files TumDataset::open
// reads and TUM's own tools (associate.py, evaluate_ate.py) accept.
#include <cmath>
#include <cstdint>
#include <sstream>

#include "euroc_csv.hpp"
#include "export_files.hpp"
#include "mav_sensors/depth_u16.hpp"
#include "export_writer.hpp"
#include "mav_sensors/tum_dataset.hpp"

namespace mav::sensors::detail {

namespace {

namespace fs = std::filesystem;

/// TUM's depth PNG scale: value = depth_m x 5000 (0.2 mm steps, at most 13.1 m).
constexpr double kDepthScale = 5000.0;

std::string camera_yaml(const SimCameraOptions& cam) {
  const world::PinholeCamera& k = cam.intrinsics;
  std::ostringstream s;
  s << "# Camera of a TUM RGB-D folder written by mav dataset export (ideal pinhole, no distortion).\n"
    << "# groundtruth.txt holds this camera's pose; T_body_cam is its mount on the vehicle body (FLU).\n"
    << "comment: front camera of the mav simulator\n"
    << "width: " << k.width_px << "\n"
    << "height: " << k.height_px << "\n"
    << "fx: " << format_exact(k.fx_px) << "\n"
    << "fy: " << format_exact(k.fy_px) << "\n"
    << "cx: " << format_exact(k.cx_px) << "\n"
    << "cy: " << format_exact(k.cy_px) << "\n"
    << "rate_hz: " << format_exact(cam.rate_hz) << "\n"
    << "depth_scale: " << format_exact(kDepthScale) << "   # depth PNG value per metre\n"
    << transform_yaml_block("T_body_cam", cam.T_body_cam);
  return s.str();
}

std::string header(const std::string& what, const std::string& columns) {
  return "# " + what + "\n# file: 'mav dataset export'\n# " + columns + "\n";
}

class TumWriter final : public ExportWriter {
 public:
  TumWriter(const fs::path& out_dir, const SimSensorsOptions& sensors, int png_compression)
      : out_(out_dir), T_body_cam_(sensors.front.T_body_cam), png_compression_(png_compression) {
    create_folder(out_ / "rgb");
    create_folder(out_ / "depth");
    write_text_file(out_ / "camera.yaml", camera_yaml(sensors.front));
    rgb_ = open_output(out_ / "rgb.txt");
    rgb_ << header("color images", "timestamp filename");
    depth_ = open_output(out_ / "depth.txt");
    depth_ << header("depth maps", "timestamp filename");
    truth_ = open_output(out_ / "groundtruth.txt");
    truth_ << header("ground truth trajectory", "timestamp tx ty tz qx qy qz qw");
    accel_ = open_output(out_ / "accelerometer.txt");
    accel_ << header("accelerometer data", "timestamp ax ay az");
  }

  void frame(const SimFrame& frame) override {
    const std::string stamp = format_tum_timestamp(frame.t_ns);
    const std::string rgb_name = "rgb/" + stamp + ".png", depth_name = "depth/" + stamp + ".png";
    write_png_file(out_ / rgb_name, frame.image_u8, png_compression_);
    rgb_ << stamp << ' ' << rgb_name << '\n';
    if (frame.depth_m.empty()) return;
    const DepthU16Counts counts = encode_depth_u16(frame.depth_m, kDepthScale, depth_u16_);
    valid_ += counts.valid;
    beyond_ += counts.beyond_range;
    write_png_file(out_ / depth_name, depth_u16_, png_compression_);
    depth_ << stamp << ' ' << depth_name << '\n';
  }

  void imu(const ImuSample& s) override {
    // TUM's accelerometer is the Kinect's; ours sits at the body origin, so rotate its
    // specific force into the camera frame (the lever arm is not modelled).
    const Eigen::Vector3d a_cam = T_body_cam_.linear().transpose() * s.accel_mps2;
    accel_ << format_tum_timestamp(s.t_ns) << ' ' << format_exact(a_cam.x()) << ' ' << format_exact(a_cam.y()) << ' '
           << format_exact(a_cam.z()) << '\n';
  }

  void truth(const ExportTruth& t) override {
    Eigen::Isometry3d T_world_body = Eigen::Isometry3d::Identity();
    T_world_body.linear() = t.state.q_world_body.toRotationMatrix();
    T_world_body.translation() = t.state.p_world_m;
    const Eigen::Isometry3d T_world_cam = T_world_body * T_body_cam_;
    const Eigen::Vector3d p = T_world_cam.translation();
    const Eigen::Quaterniond q(T_world_cam.linear());
    truth_ << format_tum_timestamp(t.t_ns);
    for (const double v : {p.x(), p.y(), p.z(), q.x(), q.y(), q.z(), q.w()}) truth_ << ' ' << format_exact(v);
    truth_ << '\n';
  }

  void finish() override {
    close_output(rgb_, out_ / "rgb.txt");
    close_output(depth_, out_ / "depth.txt");
    close_output(truth_, out_ / "groundtruth.txt");
    close_output(accel_, out_ / "accelerometer.txt");
  }

  std::size_t depth_pixels_valid() const override { return valid_; }
  std::size_t depth_pixels_beyond_range() const override { return beyond_; }

 private:
  fs::path out_;
  Eigen::Isometry3d T_body_cam_;
  int png_compression_;
  cv::Mat depth_u16_;
  std::size_t valid_ = 0, beyond_ = 0;
  OutputFile rgb_, depth_, truth_, accel_;
};

}  // namespace

std::unique_ptr<ExportWriter> make_tum_writer(const fs::path& out_dir, const SimSensorsOptions& sensors,
                                              int png_compression) {
  return std::make_unique<TumWriter>(out_dir, sensors, png_compression);
}

}  // namespace mav::sensors::detail
