// Writes the synthetic sequence in EuRoC's folder layout and file formats.
#include "mav_sensors/euroc_synthetic.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <opencv2/imgcodecs.hpp>

#include "deterministic_rng.hpp"
#include "euroc_csv.hpp"
#include "mav_config/config.hpp"
#include "mav_files/atomic_file.hpp"
#include "mav_sensors/dataset_error.hpp"
#include "synthetic_scene.hpp"

namespace mav::sensors {

namespace fs = std::filesystem;

namespace {

const char* const kOptionsName = "sensors::SyntheticOptions";

std::string number_text(double v) { return detail::format_exact(v); }

void check(bool ok, const std::string& key, const std::string& expected, double got) {
  if (!ok) throw config::ConfigError(kOptionsName, key, expected, number_text(got));
}

void write_file(const fs::path& path, const std::string& content) {
  try {
    files::write_file_atomically(path, content);  // temporary beside it, then a rename
  } catch (const std::runtime_error& e) {
    throw DatasetError(path.string(), 0, "a writable file", e.what());
  }
}

std::string transform_yaml(const Eigen::Isometry3d& T) {
  const Eigen::Matrix4d m = T.matrix();
  std::ostringstream s;
  s << "T_BS:\n  cols: 4\n  rows: 4\n  data: [";
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) {
      s << number_text(m(r, c)) << (r == 3 && c == 3 ? "]\n" : ", ");
    }
    if (r < 3) s << "\n         ";
  }
  return s.str();
}

std::string camera_yaml(const SyntheticOptions& o) {
  std::ostringstream s;
  s << "%YAML:1.0\n"
    << "# General sensor definitions.\n"
    << "sensor_type: camera\n"
    << "comment: synthetic cam0 (mav_sensors write_synthetic_euroc, seed " << o.seed << ")\n\n"
    << "# Sensor extrinsics wrt. the body-frame.\n"
    << transform_yaml(synthetic_T_body_cam(o)) << "\n"
    << "# Camera specific definitions.\n"
    << "rate_hz: " << number_text(o.camera_rate_hz) << "\n"
    << "resolution: [" << o.width_px << ", " << o.height_px << "]\n"
    << "camera_model: pinhole\n"
    << "intrinsics: [" << number_text(o.fx_px) << ", " << number_text(o.fy_px) << ", " << number_text(o.cx_px) << ", "
    << number_text(o.cy_px) << "] #fu, fv, cu, cv\n"
    << "distortion_model: radial-tangential\n"
    << "distortion_coefficients: [" << number_text(o.distortion_coefficients[0]) << ", "
    << number_text(o.distortion_coefficients[1]) << ", " << number_text(o.distortion_coefficients[2]) << ", "
    << number_text(o.distortion_coefficients[3]) << "]\n";
  return s.str();
}

std::string imu_yaml(const SyntheticOptions& o) {
  std::ostringstream s;
  s << "%YAML:1.0\n"
    << "# General sensor definitions.\n"
    << "sensor_type: imu\n"
    << "comment: synthetic imu0 (mav_sensors write_synthetic_euroc, seed " << o.seed << ")\n\n"
    << "# Sensor extrinsics wrt. the body-frame.\n"
    << transform_yaml(Eigen::Isometry3d::Identity()) << "\n"
    << "rate_hz: " << number_text(o.imu_rate_hz) << "\n\n"
    << "# inertial sensor noise model parameters (static)\n"
    << "gyroscope_noise_density: " << number_text(o.gyro_noise_density_radps_rthz) << "     # [ rad / s / sqrt(Hz) ]\n"
    << "gyroscope_random_walk: " << number_text(o.gyro_random_walk_radps2_rthz) << "       # [ rad / s^2 / sqrt(Hz) ]\n"
    << "accelerometer_noise_density: " << number_text(o.accel_noise_density_mps2_rthz) << "  # [ m / s^2 / sqrt(Hz) ]\n"
    << "accelerometer_random_walk: " << number_text(o.accel_random_walk_mps3_rthz) << "    # [ m / s^3 / sqrt(Hz) ]\n";
  return s.str();
}

void append_vector(std::string& line, const Eigen::Vector3d& v) {
  for (int i = 0; i < 3; ++i) {
    line.push_back(',');
    line += number_text(v[i]);
  }
}

}  // namespace

void SyntheticOptions::validate() const {
  const auto f = static_cast<double>(frame_count);
  check(frame_count >= 1 && frame_count <= 100000, "frame_count", "an integer in [1, 100000]", f);
  check(camera_rate_hz > 0.0 && camera_rate_hz <= 1000.0, "camera_rate_hz", "a number in (0, 1000]", camera_rate_hz);
  check(imu_rate_hz > 0.0 && imu_rate_hz <= 10000.0, "imu_rate_hz", "a number in (0, 10000]", imu_rate_hz);
  check(start_time_ns >= 0, "start_time_ns", "a non-negative timestamp", static_cast<double>(start_time_ns));
  check(width_px >= 16 && width_px <= 4096, "width_px", "an integer in [16, 4096]", width_px);
  check(height_px >= 16 && height_px <= 4096, "height_px", "an integer in [16, 4096]", height_px);
  check(fx_px > 0.0 && std::isfinite(fx_px), "fx_px", "a positive number", fx_px);
  check(fy_px > 0.0 && std::isfinite(fy_px), "fy_px", "a positive number", fy_px);
  check(cx_px >= 0.0 && cx_px <= width_px, "cx_px", "a number in [0, width_px]", cx_px);
  check(cy_px >= 0.0 && cy_px <= height_px, "cy_px", "a number in [0, height_px]", cy_px);
  for (std::size_t i = 0; i < 4; ++i) {
    const double k = distortion_coefficients[i];
    // Stronger lenses would need a more careful inverse than the renderer's fixed point.
    check(std::abs(k) <= (i < 2 ? 0.5 : 0.01), "distortion_coefficients[" + std::to_string(i) + "]",
          i < 2 ? "a number in [-0.5, 0.5]" : "a number in [-0.01, 0.01]", k);
  }
  check(std::abs(camera_pitch_down_rad) <= 1.2, "camera_pitch_down_rad", "a number in [-1.2, 1.2]",
        camera_pitch_down_rad);
  check(p_body_cam_m.allFinite() && p_body_cam_m.norm() <= 0.5, "p_body_cam_m", "a mount within 0.5 m of the body",
        p_body_cam_m.norm());
  const SyntheticMotion& m = motion;
  check(std::abs(m.forward_speed_mps) <= 20.0, "motion.forward_speed_mps", "a number in [-20, 20]",
        m.forward_speed_mps);
  // Trees stand at least 1.5 m from the centre line and are up to 0.35 m thick.
  check(std::abs(m.lateral_amplitude_m) <= 1.0, "motion.lateral_amplitude_m", "a number in [-1, 1] (tree clearance)",
        m.lateral_amplitude_m);
  check(m.height_m - std::abs(m.vertical_amplitude_m) >= 0.3 && m.height_m <= 5.0, "motion.height_m",
        "at least 0.3 m above ground at the lowest point and at most 5 m", m.height_m);
  for (const auto& [key, amplitude] : {std::pair{"motion.yaw_amplitude_rad", m.yaw_amplitude_rad},
                                       std::pair{"motion.pitch_amplitude_rad", m.pitch_amplitude_rad},
                                       std::pair{"motion.roll_amplitude_rad", m.roll_amplitude_rad}}) {
    check(std::abs(amplitude) <= 1.0, key, "a number in [-1, 1]", amplitude);
  }
  for (const auto& [key, frequency] : {std::pair{"motion.lateral_frequency_hz", m.lateral_frequency_hz},
                                       std::pair{"motion.vertical_frequency_hz", m.vertical_frequency_hz},
                                       std::pair{"motion.yaw_frequency_hz", m.yaw_frequency_hz},
                                       std::pair{"motion.pitch_frequency_hz", m.pitch_frequency_hz},
                                       std::pair{"motion.roll_frequency_hz", m.roll_frequency_hz}}) {
    check(frequency >= 0.0 && frequency <= 0.25 * imu_rate_hz, key, "a number in [0, imu_rate_hz / 4]", frequency);
  }
  check(tree_count <= 10000, "tree_count", "an integer in [0, 10000]", static_cast<double>(tree_count));
  check(gravity_mps2 > 0.0 && gravity_mps2 < 100.0, "gravity_mps2", "a number in (0, 100)", gravity_mps2);
  for (const auto& [key, density] : {std::pair{"gyro_noise_density_radps_rthz", gyro_noise_density_radps_rthz},
                                     std::pair{"gyro_random_walk_radps2_rthz", gyro_random_walk_radps2_rthz},
                                     std::pair{"accel_noise_density_mps2_rthz", accel_noise_density_mps2_rthz},
                                     std::pair{"accel_random_walk_mps3_rthz", accel_random_walk_mps3_rthz}}) {
    check(density >= 0.0 && density <= 1.0, key, "a number in [0, 1]", density);
  }
}

std::int64_t SyntheticOptions::camera_period_ns() const { return std::llround(1e9 / camera_rate_hz); }
std::int64_t SyntheticOptions::imu_period_ns() const { return std::llround(1e9 / imu_rate_hz); }

void write_synthetic_euroc(const SyntheticOptions& options, const std::string& root) {
  options.validate();
  const fs::path mav0 = fs::path(root) / "mav0";
  const fs::path cam = mav0 / "cam0";
  std::error_code ec;
  fs::create_directories(cam / "data", ec);
  if (ec) throw DatasetError((cam / "data").string(), 0, "a folder that can be created", ec.message());

  const auto seconds = [](std::int64_t offset_ns) { return static_cast<double>(offset_ns) * 1e-9; };
  const std::int64_t camera_period_ns = options.camera_period_ns();
  const std::int64_t last_frame_offset_ns = static_cast<std::int64_t>(options.frame_count - 1) * camera_period_ns;

  // Camera: render every frame from the analytic pose at its timestamp.
  const detail::SyntheticScene scene(options);
  const Eigen::Isometry3d T_body_cam = synthetic_T_body_cam(options);
  std::string frames_csv = "#timestamp [ns],filename\n";
  const std::vector<int> png_params = {cv::IMWRITE_PNG_COMPRESSION, 1};
  for (std::size_t k = 0; k < options.frame_count; ++k) {
    const std::int64_t offset_ns = static_cast<std::int64_t>(k) * camera_period_ns;
    const std::int64_t t_ns = options.start_time_ns + offset_ns;
    const SyntheticState s = synthetic_state_at(options, seconds(offset_ns));
    Eigen::Isometry3d T_world_body = Eigen::Isometry3d::Identity();
    T_world_body.linear() = s.q_world_body.toRotationMatrix();
    T_world_body.translation() = s.p_world_body_m;
    const std::string name = std::to_string(t_ns) + ".png";
    const fs::path png = cam / "data" / name;
    files::AtomicFileWriter file(png);
    bool written = false;
    try {
      written = cv::imwrite(file.tmp_path().string(), scene.render(T_world_body * T_body_cam), png_params);
    } catch (const cv::Exception& e) {
      throw DatasetError(png.string(), 0, "a writable PNG file", e.what());
    }
    if (!written) throw DatasetError(png.string(), 0, "a writable PNG file", "cannot write it");
    try {
      file.commit();
    } catch (const std::runtime_error& e) {
      throw DatasetError(png.string(), 0, "a writable PNG file", e.what());
    }
    frames_csv += std::to_string(t_ns) + "," + name + "\n";
  }
  write_file(cam / "data.csv", frames_csv);
  write_file(cam / "sensor.yaml", camera_yaml(options));

  // IMU and ground truth over the same span, sampled from the analytic derivatives.
  const std::int64_t imu_period_ns = options.imu_period_ns();
  const std::int64_t imu_count = last_frame_offset_ns / imu_period_ns + 1;
  detail::DeterministicRng noise(options.seed * 0x9E3779B97F4A7C15ull + 4);
  const double gyro_sigma = options.gyro_noise_density_radps_rthz * std::sqrt(options.imu_rate_hz);
  const double accel_sigma = options.accel_noise_density_mps2_rthz * std::sqrt(options.imu_rate_hz);
  std::string imu_csv =
      "#timestamp [ns],w_RS_S_x [rad s^-1],w_RS_S_y [rad s^-1],w_RS_S_z [rad s^-1],"
      "a_RS_S_x [m s^-2],a_RS_S_y [m s^-2],a_RS_S_z [m s^-2]\n";
  std::string truth_csv =
      "#timestamp, p_RS_R_x [m], p_RS_R_y [m], p_RS_R_z [m], q_RS_w [], q_RS_x [], q_RS_y [], q_RS_z [], "
      "v_RS_R_x [m s^-1], v_RS_R_y [m s^-1], v_RS_R_z [m s^-1], b_w_RS_S_x [rad s^-1], b_w_RS_S_y [rad s^-1], "
      "b_w_RS_S_z [rad s^-1], b_a_RS_S_x [m s^-2], b_a_RS_S_y [m s^-2], b_a_RS_S_z [m s^-2]\n";
  for (std::int64_t i = 0; i < imu_count; ++i) {
    const std::int64_t offset_ns = i * imu_period_ns;
    const std::string stamp = std::to_string(options.start_time_ns + offset_ns);
    auto [gyro, accel] = synthetic_imu_reading(options, seconds(offset_ns));
    if (options.add_imu_noise) {
      for (int a = 0; a < 3; ++a) gyro[a] += gyro_sigma * noise.normal();
      for (int a = 0; a < 3; ++a) accel[a] += accel_sigma * noise.normal();
    }
    std::string line = stamp;
    append_vector(line, gyro);
    append_vector(line, accel);
    imu_csv += line + "\n";

    const SyntheticState s = synthetic_state_at(options, seconds(offset_ns));
    const Eigen::Quaterniond& q = s.q_world_body;
    line = stamp;
    append_vector(line, s.p_world_body_m);
    for (const double c : {q.w(), q.x(), q.y(), q.z()}) {
      line.push_back(',');
      line += number_text(c);
    }
    append_vector(line, s.v_world_body_mps);
    line += ",0,0,0,0,0,0";  // biases: the synthetic IMU has none
    truth_csv += line + "\n";
  }
  if (options.write_imu) {
    const fs::path imu = mav0 / "imu0";
    fs::create_directories(imu, ec);
    if (ec) throw DatasetError(imu.string(), 0, "a folder that can be created", ec.message());
    write_file(imu / "data.csv", imu_csv);
    write_file(imu / "sensor.yaml", imu_yaml(options));
  }
  if (options.write_ground_truth) {
    const fs::path gt = mav0 / "state_groundtruth_estimate0";
    fs::create_directories(gt, ec);
    if (ec) throw DatasetError(gt.string(), 0, "a folder that can be created", ec.message());
    write_file(gt / "data.csv", truth_csv);
  }
}

}  // namespace mav::sensors
