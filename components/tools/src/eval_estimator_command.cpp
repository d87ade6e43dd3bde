// `mav eval estimator`: the optical-flow state estimator (seed Sec. V-B) on a simulated flight
// (the sensor models over a closed-form path through a forest) against the truth: velocity RMSE,
// position drift relative to the distance flown, height error, final yaw error, cost per update;
// with --out a top-down plot of the estimated and true paths, the velocity error over time and
// the samples as CSV.
#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <nlohmann/json.hpp>

#include "config_path.hpp"
#include "eval_command.hpp"
#include "mav_evaluation/charts.hpp"
#include "mav_files/atomic_file.hpp"
#include "mav_state_estimator_eval/estimator_eval.hpp"

namespace mav::tools {

namespace {

struct EvalEstimatorFlags {
  std::string world = "config/world/forest_low.yaml";
  std::string path = "straight:speed=1.5,duration=67";
  std::string config = "config/state_estimator/sim.yaml";
  std::uint64_t imu_seed = 11;
  std::uint64_t range_seed = 12;
  std::string out;
  bool json = false;
};

void write_outputs(const EvalEstimatorFlags& flags, const state_estimator::EstimatorEvalResult& r) {
  namespace fs = std::filesystem;
  fs::create_directories(flags.out);
  evaluation::LinePlot top;
  top.title = "state estimator, top-down: estimate vs truth";
  top.x_label = "x [m]";
  top.y_label = "y [m]";
  top.equal_aspect = true;
  evaluation::LineSeries truth{"truth", {}, {}, cv::Scalar(60, 60, 60)}, est{"estimate", {}, {}};
  evaluation::LinePlot vel;
  vel.title = "horizontal velocity error |v_est - v_true|";
  vel.x_label = "t [s]";
  vel.y_label = "error [m/s]";
  evaluation::LineSeries err{"velocity error", {}, {}};
  err.thickness_px = 1;
  std::ostringstream csv;
  csv << "t_s,px_est,py_est,pz_est,px_true,py_true,pz_true,vx_est,vy_est,vz_est,vx_true,vy_true,vz_true,h_est,h_true,"
         "yaw_err_rad,vel_sigma_xy_mps,inliers\n";
  for (const auto& s : r.samples) {
    truth.x.push_back(s.pos_true_w_m[0]);
    truth.y.push_back(s.pos_true_w_m[1]);
    est.x.push_back(s.pos_est_w_m[0]);
    est.y.push_back(s.pos_est_w_m[1]);
    err.x.push_back(s.t_s);
    err.y.push_back(std::hypot(s.vel_est_w_mps[0] - s.vel_true_w_mps[0], s.vel_est_w_mps[1] - s.vel_true_w_mps[1]));
    csv << s.t_s;
    for (const double v : s.pos_est_w_m) csv << ',' << v;
    for (const double v : s.pos_true_w_m) csv << ',' << v;
    for (const double v : s.vel_est_w_mps) csv << ',' << v;
    for (const double v : s.vel_true_w_mps) csv << ',' << v;
    csv << ',' << s.height_est_m << ',' << s.height_true_m << ',' << s.yaw_err_rad << ',' << s.vel_sigma_xy_mps << ','
        << s.inliers << '\n';
  }
  files::write_file_atomically(flags.out + "/estimator_samples.csv", csv.str());
  top.series = {truth, est};
  vel.series = {err};
  evaluation::write_png(flags.out + "/estimator_top_down.png", evaluation::draw_line_plot(top, cv::Size(1100, 500)));
  evaluation::write_png(flags.out + "/estimator_velocity_error.png", evaluation::draw_line_plot(vel, cv::Size(1100, 400)));
}

int run_eval_estimator(const EvalEstimatorFlags& flags) {
  state_estimator::EstimatorEvalOptions o;
  o.world_file = resolve_config_path(flags.world);
  o.path = sensors::PathSpec::parse(flags.path);
  o.sensors.imu.seed = flags.imu_seed;
  o.sensors.range.seed = flags.range_seed;
  const std::string config = resolve_config_path(flags.config);
  if (std::filesystem::exists(config)) {
    const config::Node node = config::Node::load_file(config);
    if (node.has("estimator")) o.estimator = state_estimator::StateEstimatorOptions::from_config(node.child("estimator"));
  }
  o.on_progress = [](const state_estimator::EstimatorEvalProgress& p) {
    if (static_cast<int>(p.t_s) % 10 == 0) std::fprintf(stderr, "estimator: %.0f / %.0f s\n", p.t_s, p.duration_s);
  };
  const state_estimator::EstimatorEvalResult r = state_estimator::evaluate_on_path(o);
  if (!flags.out.empty()) write_outputs(flags, r);
  if (flags.json) {
    std::cout << nlohmann::ordered_json{{"world", flags.world},
                                        {"path", r.path_spec},
                                        {"duration_s", r.duration_s},
                                        {"distance_m", r.distance_m},
                                        {"camera_updates", r.camera_updates},
                                        {"vel_rmse_mps", r.vel_rmse_mps},
                                        {"vel_rmse_xy_mps", r.vel_rmse_xy_mps},
                                        {"drift_xy_m", r.drift_xy_m},
                                        {"drift_fraction", r.drift_fraction},
                                        {"height_rmse_m", r.height_rmse_m},
                                        {"yaw_err_final_deg", r.yaw_err_final_rad * 180.0 / M_PI},
                                        {"frames_textureless", r.frames_textureless},
                                        {"range_dropouts", r.range_dropouts},
                                        {"frame_update_us", r.frame_update_us},
                                        {"imu_update_us", r.imu_update_us}}
                     .dump(2)
              << std::endl;
    return 0;
  }
  std::printf("state estimator over %.1f m (%s, %s)\n", r.distance_m, r.path_spec.c_str(), flags.world.c_str());
  std::printf("  velocity RMSE %.3f m/s (horizontal %.3f), drift %.2f m = %.2f %% of the distance\n", r.vel_rmse_mps,
              r.vel_rmse_xy_mps, r.drift_xy_m, 100.0 * r.drift_fraction);
  std::printf("  height RMSE %.3f m, final yaw error %.2f deg, %llu range dropouts, %llu textureless frames\n",
              r.height_rmse_m, r.yaw_err_final_rad * 180.0 / M_PI, static_cast<unsigned long long>(r.range_dropouts),
              static_cast<unsigned long long>(r.frames_textureless));
  std::printf("  cost: %.0f us per camera frame, %.2f us per IMU sample\n", r.frame_update_us, r.imu_update_us);
  return 0;
}

}  // namespace

void add_eval_estimator_command(CLI::App& eval) {
  auto flags = std::make_shared<EvalEstimatorFlags>();
  CLI::App* cmd = eval.add_subcommand(
      "estimator", "optical-flow state estimator (seed Sec. V-B) on a simulated flight: velocity RMSE, drift");
  cmd->add_option("--world", flags->world, "world config")->capture_default_str();
  cmd->add_option("--path", flags->path, "path spec (see mav dataset export --help)")->capture_default_str();
  cmd->add_option("--config", flags->config, "state estimator node config (its estimator: section)")->capture_default_str();
  cmd->add_option("--imu-seed", flags->imu_seed, "IMU noise seed")->capture_default_str();
  cmd->add_option("--range-seed", flags->range_seed, "range sensor seed")->capture_default_str();
  cmd->add_option("--out", flags->out, "folder for the plots and the samples CSV");
  cmd->add_flag("--json", flags->json, "machine-readable summary");
  cmd->callback([flags] {
    const int rc = run_eval_estimator(*flags);
    if (rc != 0) throw CLI::RuntimeError(rc);
  });
}

}  // namespace mav::tools
