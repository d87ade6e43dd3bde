// Export writer for the EuRoC ASL layout, the files and columns EurocDataset::open reads.
#include <sstream>

#include "euroc_csv.hpp"
#include "export_files.hpp"
#include "mav_sensors/depth_u16.hpp"
#include "export_writer.hpp"

namespace mav::sensors::detail {

namespace {

namespace fs = std::filesystem;

/// depth0 PNG value per metre: millimetres, so 16 bits reach 65.5 m (TUM's x5000 stops at 13.1 m,
/// short of the forest's 20 m depth bins).
constexpr double kEurocDepthScale = 1000.0;

std::string camera_sensor_yaml(const SimCameraOptions& cam) {
  const world::PinholeCamera& k = cam.intrinsics;
  std::ostringstream s;
  s << "%YAML:1.0\n"
    << "# General sensor definitions.\n"
    << "sensor_type: camera\n"
    << "comment: front camera of the mav simulator (mav dataset export), ideal pinhole\n\n"
    << "# Sensor extrinsics wrt. the body-frame (FLU vehicle body; the IMU sits at its origin).\n"
    << transform_yaml_block("T_BS", cam.T_body_cam) << "\n"
    << "# Camera specific definitions.\n"
    << "rate_hz: " << format_exact(cam.rate_hz) << "\n"
    << "resolution: [" << k.width_px << ", " << k.height_px << "]\n"
    << "camera_model: pinhole\n"
    << "intrinsics: [" << format_exact(k.fx_px) << ", " << format_exact(k.fy_px) << ", " << format_exact(k.cx_px)
    << ", " << format_exact(k.cy_px) << "] #fu, fv, cu, cv\n"
    << "distortion_model: radial-tangential\n"
    << "distortion_coefficients: [0, 0, 0, 0]\n";
  return s.str();
}

/// The true depth of every cam0 frame, an extension of the EuRoC layout (real EuRoC has no
/// depth): mav0/depth0/data/<t_ns>.png, 16-bit z depth in millimetres (0 = sky or beyond
/// 65.5 m), same pixels and timestamps as cam0.
std::string depth_sensor_yaml(const SimCameraOptions& cam) {
  std::ostringstream s;
  s << "%YAML:1.0\n"
    << "sensor_type: depth\n"
    << "comment: true z depth of each cam0 frame from the mav simulator (mav dataset export)\n"
    << "depth_scale: " << format_exact(kEurocDepthScale) << "   # PNG value per metre; 0 = no depth\n"
    << "resolution: [" << cam.intrinsics.width_px << ", " << cam.intrinsics.height_px << "]\n"
    << "same_as: cam0\n";
  return s.str();
}

std::string imu_sensor_yaml(const SimImuOptions& imu) {
  std::ostringstream s;
  s << "%YAML:1.0\n"
    << "# General sensor definitions.\n"
    << "sensor_type: imu\n"
    << "comment: simulated IMU of the mav simulator (mav dataset export, seed " << imu.seed << ")\n\n"
    << "# Sensor extrinsics wrt. the body-frame.\n"
    << transform_yaml_block("T_BS", Eigen::Isometry3d::Identity()) << "\n"
    << "rate_hz: " << format_exact(imu.rate_hz) << "\n\n"
    << "# inertial sensor noise model parameters (static)\n"
    << "gyroscope_noise_density: " << format_exact(imu.gyro_noise_density_radps_rthz)
    << "     # [ rad / s / sqrt(Hz) ]   ( gyro \"white noise\" )\n"
    << "gyroscope_random_walk: " << format_exact(imu.gyro_bias_random_walk_radps2_rthz)
    << "       # [ rad / s^2 / sqrt(Hz) ] ( gyro bias diffusion )\n"
    << "accelerometer_noise_density: " << format_exact(imu.accel_noise_density_mps2_rthz)
    << "  # [ m / s^2 / sqrt(Hz) ]   ( accel \"white noise\" )\n"
    << "accelerometer_random_walk: " << format_exact(imu.accel_bias_random_walk_mps3_rthz)
    << "    # [ m / s^3 / sqrt(Hz) ].  ( accel bias diffusion )\n";
  return s.str();
}

void append(std::string& line, const Eigen::Vector3d& v) {
  for (int i = 0; i < 3; ++i) {
    line.push_back(',');  // (not "," + text: GCC 12 warns falsely about that, -Wrestrict)
    line += format_exact(v[i]);
  }
}

class EurocWriter final : public ExportWriter {
 public:
  EurocWriter(const fs::path& out_dir, const SimSensorsOptions& sensors, int png_compression)
      : mav0_(out_dir / "mav0"), png_compression_(png_compression) {
    create_folder(mav0_ / "cam0" / "data");
    create_folder(mav0_ / "depth0" / "data");
    create_folder(mav0_ / "imu0");
    create_folder(mav0_ / "state_groundtruth_estimate0");
    write_text_file(mav0_ / "cam0" / "sensor.yaml", camera_sensor_yaml(sensors.front));
    write_text_file(mav0_ / "depth0" / "sensor.yaml", depth_sensor_yaml(sensors.front));
    write_text_file(mav0_ / "imu0" / "sensor.yaml", imu_sensor_yaml(sensors.imu));
    frames_ = open_output(mav0_ / "cam0" / "data.csv");
    frames_ << "#timestamp [ns],filename\n";
    depth_ = open_output(mav0_ / "depth0" / "data.csv");
    depth_ << "#timestamp [ns],filename\n";
    imu_ = open_output(mav0_ / "imu0" / "data.csv");
    imu_ << "#timestamp [ns],w_RS_S_x [rad s^-1],w_RS_S_y [rad s^-1],w_RS_S_z [rad s^-1],"
            "a_RS_S_x [m s^-2],a_RS_S_y [m s^-2],a_RS_S_z [m s^-2]\n";
    truth_ = open_output(mav0_ / "state_groundtruth_estimate0" / "data.csv");
    truth_ << "#timestamp, p_RS_R_x [m], p_RS_R_y [m], p_RS_R_z [m], q_RS_w [], q_RS_x [], q_RS_y [], q_RS_z [], "
              "v_RS_R_x [m s^-1], v_RS_R_y [m s^-1], v_RS_R_z [m s^-1], b_w_RS_S_x [rad s^-1], "
              "b_w_RS_S_y [rad s^-1], b_w_RS_S_z [rad s^-1], b_a_RS_S_x [m s^-2], b_a_RS_S_y [m s^-2], "
              "b_a_RS_S_z [m s^-2]\n";
  }

  void frame(const SimFrame& frame) override {
    const std::string name = std::to_string(frame.t_ns) + ".png";
    write_png_file(mav0_ / "cam0" / "data" / name, frame.image_u8, png_compression_);
    frames_ << frame.t_ns << ',' << name << '\n';
    if (frame.depth_m.empty()) return;
    const DepthU16Counts counts = encode_depth_u16(frame.depth_m, kEurocDepthScale, depth_u16_);
    valid_ += counts.valid;
    beyond_ += counts.beyond_range;
    write_png_file(mav0_ / "depth0" / "data" / name, depth_u16_, png_compression_);
    depth_ << frame.t_ns << ',' << name << '\n';
  }

  void imu(const ImuSample& s) override {
    std::string line = std::to_string(s.t_ns);
    append(line, s.gyro_radps);
    append(line, s.accel_mps2);
    imu_ << line << '\n';
  }

  void truth(const ExportTruth& t) override {
    const Eigen::Quaterniond& q = t.state.q_world_body;
    std::string line = std::to_string(t.t_ns);
    append(line, t.state.p_world_m);
    for (const double c : {q.w(), q.x(), q.y(), q.z()}) {
      line.push_back(',');
      line += format_exact(c);
    }
    append(line, t.state.v_world_mps);
    append(line, t.gyro_bias_radps);
    append(line, t.accel_bias_mps2);
    truth_ << line << '\n';
  }

  std::size_t depth_pixels_valid() const override { return valid_; }
  std::size_t depth_pixels_beyond_range() const override { return beyond_; }

  void finish() override {
    close_output(frames_, mav0_ / "cam0" / "data.csv");
    close_output(depth_, mav0_ / "depth0" / "data.csv");
    close_output(imu_, mav0_ / "imu0" / "data.csv");
    close_output(truth_, mav0_ / "state_groundtruth_estimate0" / "data.csv");
  }

 private:
  fs::path mav0_;
  int png_compression_;
  OutputFile frames_, depth_, imu_, truth_;
  cv::Mat depth_u16_;
  std::size_t valid_ = 0, beyond_ = 0;
};

}  // namespace

std::unique_ptr<ExportWriter> make_euroc_writer(const fs::path& out_dir, const SimSensorsOptions& sensors,
                                                int png_compression) {
  return std::make_unique<EurocWriter>(out_dir, sensors, png_compression);
}

}  // namespace mav::sensors::detail
