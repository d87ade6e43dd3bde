// `mav mission`: the controller's simulated flights, in-process and DDS-free (the truth stands in
// for the state estimate): `excite` flies the calm-air identification flight whose log `mav sysid`
// learns the model from; `course` flies the fixed course of 5 m segments with pure pursuit + LQR
// in a chosen wind, with and without the wind correction (seed Sec. V-C); `receding` flies a long
// guide path receding-horizon (a fresh 5 m trajectory from the vehicle every 0.1 s, as the planner
// sends them) in the simulator's wind of config/sim/sim.yaml and reports the speed it holds.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <nlohmann/json.hpp>

#include "config_path.hpp"
#include "controller_commands.hpp"
#include "mav_controller/flight_log.hpp"
#include "mav_controller_eval/receding_horizon.hpp"
#include "mav_controller_eval/sim_loop.hpp"
#include "mav_evaluation/charts.hpp"
#include "mav_files/atomic_file.hpp"
#include "mav_sim/wind.hpp"

namespace mav::tools {

namespace {

struct ExciteFlags {
  controller::eval::ExcitationOptions options;
  std::string log;
  bool json = false;
};

struct CourseFlags {
  std::string model = "config/controller/model.yaml";
  std::string controller_config = "config/controller/controller.yaml";
  std::uint64_t seed = 1;
  std::vector<double> wind_mean_mps{0.0, 3.0, 0.0};
  double gust_mps = 2.0;
  double gust_rate_per_s = 0.1;
  bool calm = false;
  bool compare = false;
  std::string log;
  std::string out;
  bool json = false;
};

struct RecedingFlags {
  std::string model = "config/controller/model.yaml";
  std::string controller_config = "config/controller/controller.yaml";
  std::string sim_config = "config/sim/sim.yaml";
  std::uint64_t seed = 3;
  bool seed_given = false;
  double duration_s = 180.0;
  double speed_mps = 1.5;
  bool calm = false;
  bool no_correction = false;
  std::string csv;
  bool json = false;
};

int run_excite(const ExciteFlags& flags) {
  const auto samples = controller::eval::run_excitation(flags.options);
  controller::write_flight_log_csv(flags.log, samples);
  if (flags.json) {
    std::cout << nlohmann::ordered_json{{"log", flags.log},
                                        {"samples", samples.size()},
                                        {"duration_s", flags.options.duration_s},
                                        {"control_rate_hz", flags.options.control_rate_hz},
                                        {"seed", flags.options.seed}}
                     .dump(2)
              << std::endl;
  } else {
    std::cout << "excitation flight (calm air, seed " << flags.options.seed << "): " << samples.size() << " samples over "
              << flags.options.duration_s << " s at " << flags.options.control_rate_hz << " Hz written to " << flags.log
              << "\nnext: mav sysid --log " << flags.log << " --out MODEL.yaml\n";
  }
  return 0;
}

std::vector<controller::FlightSample> flight_log_of(const controller::eval::CourseResult& r) {
  std::vector<controller::FlightSample> samples;
  for (const auto& s : r.steps) {
    if (s.mode == controller::ControllerMode::kNoState) continue;
    samples.push_back({s.t_ns, s.x, s.u});
  }
  return samples;
}

nlohmann::ordered_json course_json(const controller::eval::CourseResult& r) {
  return {{"rmse_m", r.rmse_m},   {"max_error_m", r.max_error_m}, {"duration_s", r.duration_s},
          {"completed", r.completed}, {"contacts", r.contacts}};
}

void add_path(evaluation::LinePlot& plot, const std::string& name, const controller::eval::CourseResult& r) {
  evaluation::LineSeries s;
  s.name = name;
  for (const auto& step : r.steps) {
    s.x.push_back(step.x(controller::kX));
    s.y.push_back(step.x(controller::kY));
  }
  plot.series.push_back(std::move(s));
}

/// The controller node's file: its `controller:` section holds the ControllerOptions.
controller::ControllerOptions load_controller_options(const std::string& path_flag) {
  const std::string controller_path = resolve_config_path(path_flag);
  controller::ControllerOptions options;
  if (std::filesystem::exists(controller_path)) {
    const config::Node node = config::Node::load_file(controller_path);
    if (node.has("controller")) options = controller::ControllerOptions::from_config(node.child("controller"));
  }
  return options;
}

int run_course(const CourseFlags& flags) {
  const controller::LinearModel model = controller::LinearModel::load_yaml(resolve_config_path(flags.model));
  const controller::ControllerOptions options = load_controller_options(flags.controller_config);
  const controller::Trajectory course = controller::eval::make_course();
  controller::eval::CourseOptions co;
  co.control_rate_hz = 1.0 / model.dt_s;
  if (!flags.calm) {
    if (flags.wind_mean_mps.size() != 3) throw config::ConfigError("mav mission course", "--wind-mean-mps", "3 numbers", std::to_string(flags.wind_mean_mps.size()));
    co.wind = controller::eval::eval_wind(
        flags.seed, Eigen::Vector3d(flags.wind_mean_mps[0], flags.wind_mean_mps[1], flags.wind_mean_mps[2]),
        flags.gust_mps, flags.gust_rate_per_s);
  }
  const auto with = controller::eval::fly_course(model, options, course, co);
  std::optional<controller::eval::CourseResult> without;
  if (flags.compare) {
    controller::ControllerOptions off = options;
    off.wind_correction = false;
    without = controller::eval::fly_course(model, off, course, co);
  }
  if (!flags.log.empty()) controller::write_flight_log_csv(flags.log, flight_log_of(with));
  if (!flags.out.empty()) {
    std::filesystem::create_directories(flags.out);
    evaluation::LinePlot plot;
    plot.title = "fixed course, top-down (world x forward, y left)";
    plot.x_label = "x [m]";
    plot.y_label = "y [m]";
    plot.equal_aspect = true;
    evaluation::LineSeries planned;
    planned.name = "course";
    planned.color_bgr = cv::Scalar(60, 60, 60);
    planned.thickness_px = 1;
    for (const auto& p : course.points) {
      planned.x.push_back(p.pos_w_m.x());
      planned.y.push_back(p.pos_w_m.y());
    }
    plot.series.push_back(planned);
    add_path(plot, options.wind_correction ? "flown, wind correction" : "flown, no wind correction", with);
    if (without) add_path(plot, "flown, no wind correction", *without);
    evaluation::write_png(flags.out + "/course_top_down.png", evaluation::draw_line_plot(plot, cv::Size(1000, 500)));
  }
  if (flags.json) {
    nlohmann::ordered_json out = {{"model", flags.model},
                                  {"wind", flags.calm ? "calm" : "mean + gusts"},
                                  {"seed", flags.seed},
                                  {"course_segments", 12},
                                  {"with_correction", course_json(with)}};
    if (without) {
      out["without_correction"] = course_json(*without);
      out["rmse_ratio_with_over_without"] = with.rmse_m / without->rmse_m;
    }
    std::cout << out.dump(2) << std::endl;
    return 0;
  }
  std::printf("course of 12 x 5 m in %s: cross-track RMSE %.3f m (max %.3f m), %.1f s, %s\n",
              flags.calm ? "calm air" : "wind", with.rmse_m, with.max_error_m, with.duration_s,
              with.completed ? "completed" : "NOT completed");
  if (without) {
    std::printf("  without the wind correction: RMSE %.3f m (max %.3f m), %s; ratio with / without %.2f\n",
                without->rmse_m, without->max_error_m, without->completed ? "completed" : "NOT completed",
                with.rmse_m / without->rmse_m);
  }
  return 0;
}

void write_receding_csv(const std::string& path, const controller::eval::RecedingHorizonResult& r) {
  std::ostringstream f;
  f << "t_s,x_m,y_m,vx_mps,vy_mps,yaw_rad,speed_mps,ref_speed_mps,vx_ref_mps,vy_ref_mps,roll_w_rad,pitch_w_rad,"
       "yaw_rate_radps,ss_roll_w_rad,ss_pitch_w_rad,ss_yaw_rate_radps,bias_x_m,bias_y_m,bias_vx_mps,bias_vy_mps,"
       "var_vx,var_vy,applied,saturated,mode,cross_track_m,wind_x_mps,wind_y_mps\n";
  f << std::setprecision(7);
  for (const auto& s : r.steps) {
    f << 1e-9 * static_cast<double>(s.t_ns);
    for (int i = 0; i < controller::kStateDim; ++i) f << ',' << s.x(i);
    f << ',' << s.speed_mps << ',' << s.ref_speed_mps << ',' << s.x_ref(controller::kVx) << ','
      << s.x_ref(controller::kVy);
    for (int i = 0; i < controller::kInputDim; ++i) f << ',' << s.u(i);
    for (int i = 0; i < controller::kInputDim; ++i) f << ',' << s.u_steady(i);
    for (int i = 0; i < 4; ++i) f << ',' << s.wind.bias(i);
    f << ',' << s.wind.error_variance(controller::kVx) << ',' << s.wind.error_variance(controller::kVy) << ','
      << (s.wind.applied ? 1 : 0) << ',' << (s.saturated ? 1 : 0) << ',' << controller::to_string(s.mode) << ','
      << s.cross_track_m << ',' << s.wind_true_world_mps.x() << ',' << s.wind_true_world_mps.y() << '\n';
  }
  try {
    files::write_file_atomically(path, f.str());
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(std::string("mav mission receding: cannot write ") + e.what());
  }
}

int run_receding(const RecedingFlags& flags) {
  const controller::LinearModel model = controller::LinearModel::load_yaml(resolve_config_path(flags.model));
  controller::ControllerOptions options = load_controller_options(flags.controller_config);
  if (flags.no_correction) options.wind_correction = false;
  controller::eval::RecedingHorizonOptions ro;
  ro.control_rate_hz = 1.0 / model.dt_s;
  ro.duration_s = flags.duration_s;
  ro.speed_mps = flags.speed_mps;
  if (!flags.calm) {
    // The simulator's own wind (its `simulation: wind:` section), else the same built in.
    const std::string sim_path = resolve_config_path(flags.sim_config);
    ro.wind = controller::eval::deploy_wind();
    if (std::filesystem::exists(sim_path)) {
      const config::Node node = config::Node::load_file(sim_path);
      if (node.has("simulation") && node.child("simulation").has("wind"))
        ro.wind = sim::WindOptions::from_config(node.child("simulation").child("wind"));
    }
    if (flags.seed_given) ro.wind.seed = flags.seed;
  }
  const controller::Trajectory guide = controller::eval::make_guide_path(std::max(60.0, 1.5 * flags.speed_mps * flags.duration_s));
  const auto r = controller::eval::fly_receding_horizon(model, options, guide, ro);
  if (!flags.csv.empty()) write_receding_csv(flags.csv, r);
  // Speed per 10 s window, the figure that shows a runaway.
  nlohmann::ordered_json windows = nlohmann::ordered_json::array();
  const std::int64_t t0 = r.steps.empty() ? 0 : r.steps.front().t_ns;
  for (std::size_t i = 0; i < r.steps.size();) {
    const double w0 = std::floor(1e-9 * static_cast<double>(r.steps[i].t_ns - t0) / 10.0) * 10.0;
    double sum = 0.0, vmax = 0.0, bias = 0.0;
    long n = 0, applied = 0;
    for (; i < r.steps.size() && 1e-9 * static_cast<double>(r.steps[i].t_ns - t0) < w0 + 10.0; ++i, ++n) {
      sum += r.steps[i].speed_mps;
      vmax = std::max(vmax, r.steps[i].speed_mps);
      bias = std::max(bias, std::abs(r.steps[i].wind.bias(controller::kVx)));
      applied += r.steps[i].wind.applied ? 1 : 0;
    }
    windows.push_back({{"t0_s", w0},
                       {"mean_speed_mps", sum / static_cast<double>(std::max(1L, n))},
                       {"max_speed_mps", vmax},
                       {"max_abs_bias_vx", bias},
                       {"fraction_applied", static_cast<double>(applied) / static_cast<double>(std::max(1L, n))}});
  }
  nlohmann::ordered_json out = {{"model", flags.model},
                                {"wind", flags.calm ? "calm" : "sim"},
                                {"wind_seed", ro.wind.seed},
                                {"wind_correction", options.wind_correction},
                                {"duration_s", 1e-9 * static_cast<double>(r.steps.empty() ? 0 : r.steps.back().t_ns - t0)},
                                {"distance_m", r.distance_m},
                                {"mean_speed_mps", r.mean_speed_mps},
                                {"max_speed_mps", r.max_speed_mps},
                                {"rms_speed_error_mps", r.rms_speed_error_mps},
                                {"fraction_applied", r.fraction_applied},
                                {"fraction_saturated", r.fraction_saturated},
                                {"rejected_trajectories", r.rejected_trajectories},
                                {"windows_10s", windows}};
  if (flags.json) {
    std::cout << out.dump(2) << std::endl;
    return 0;
  }
  std::printf("receding-horizon flight, %.0f m in %.1f s at %.2f m/s reference (%s, wind correction %s):\n"
              "  speed mean %.2f m/s, max %.2f m/s, RMS error %.2f m/s; bias applied %.0f %%, saturated %.0f %%\n",
              r.distance_m, out["duration_s"].get<double>(), flags.speed_mps, flags.calm ? "calm" : "simulator wind",
              options.wind_correction ? "on" : "off", r.mean_speed_mps, r.max_speed_mps, r.rms_speed_error_mps,
              100.0 * r.fraction_applied, 100.0 * r.fraction_saturated);
  for (const auto& w : windows)
    std::printf("  t %5.0f s: speed mean %.2f max %.2f m/s, max |bias vx| %.3f, applied %.0f %%\n",
                w["t0_s"].get<double>(), w["mean_speed_mps"].get<double>(), w["max_speed_mps"].get<double>(),
                w["max_abs_bias_vx"].get<double>(), 100.0 * w["fraction_applied"].get<double>());
  return 0;
}

}  // namespace

void register_mission_command(CLI::App& app) {
  CLI::App* mission = app.add_subcommand("mission", "simulated controller flights in-process (no DDS)");
  mission->require_subcommand(1);

  auto ex = std::make_shared<ExciteFlags>();
  CLI::App* excite = mission->add_subcommand("excite", "calm-air identification flight -> flight log for mav sysid");
  excite->add_option("--log", ex->log, "flight log CSV to write")->required();
  excite->add_option("--seed", ex->options.seed, "excitation sequence seed")->capture_default_str();
  excite->add_option("--duration-s", ex->options.duration_s, "flight length, s")
      ->check(CLI::Range(5.0, 36000.0))
      ->capture_default_str();
  excite->add_option("--rate-hz", ex->options.control_rate_hz, "control (and model) rate, Hz")
      ->check(CLI::Range(1.0, 500.0))
      ->capture_default_str();
  excite->add_flag("--json", ex->json, "machine-readable summary");
  excite->callback([ex] {
    const int rc = run_excite(*ex);
    if (rc != 0) throw CLI::RuntimeError(rc);
  });

  auto co = std::make_shared<CourseFlags>();
  CLI::App* course = mission->add_subcommand(
      "course", "fly the fixed course of 12 x 5 m segments with pure pursuit + LQR in gusty wind");
  course->add_option("--model", co->model, "learned model YAML")->capture_default_str();
  course->add_option("--controller", co->controller_config, "controller options YAML")->capture_default_str();
  course->add_option("--seed", co->seed, "wind seed")->capture_default_str();
  course->add_option("--wind-mean-mps", co->wind_mean_mps, "mean wind, world x y z, m/s")->expected(3)->capture_default_str();
  course->add_option("--gust-mps", co->gust_mps, "peak gust speed, m/s")->check(CLI::Range(0.0, 20.0))->capture_default_str();
  course->add_option("--gust-rate", co->gust_rate_per_s, "gusts per second")->check(CLI::Range(0.0, 10.0))->capture_default_str();
  course->add_flag("--calm", co->calm, "no wind at all");
  course->add_flag("--compare", co->compare, "also fly without the wind correction and report the RMSE ratio");
  course->add_option("--log", co->log, "write the flight log (with correction) as CSV, e.g. for mav eval wind");
  course->add_option("--out", co->out, "folder for course_top_down.png");
  course->add_flag("--json", co->json, "machine-readable summary");
  course->callback([co] {
    const int rc = run_course(*co);
    if (rc != 0) throw CLI::RuntimeError(rc);
  });

  auto rh = std::make_shared<RecedingFlags>();
  CLI::App* receding = mission->add_subcommand(
      "receding", "fly a long guide path receding-horizon (fresh 5 m trajectory every 0.1 s) in the simulator's wind");
  receding->add_option("--model", rh->model, "learned model YAML")->capture_default_str();
  receding->add_option("--controller", rh->controller_config, "controller options YAML")->capture_default_str();
  receding->add_option("--sim-config", rh->sim_config, "simulator YAML whose simulation.wind is flown")->capture_default_str();
  receding->add_option("--seed", rh->seed, "wind seed (default: the simulator file's)");
  receding->add_option("--duration-s", rh->duration_s, "flight length, s")->check(CLI::Range(5.0, 3600.0))->capture_default_str();
  receding->add_option("--speed-mps", rh->speed_mps, "the trajectories' point speed, m/s")->check(CLI::Range(0.1, 3.0))->capture_default_str();
  receding->add_flag("--calm", rh->calm, "no wind at all");
  receding->add_flag("--no-wind-correction", rh->no_correction, "estimate the wind bias but do not feed it forward");
  receding->add_option("--csv", rh->csv, "write the per-step series (state, reference, command, bias) as CSV");
  receding->add_flag("--json", rh->json, "machine-readable summary");
  receding->callback([rh, receding] {
    rh->seed_given = receding->count("--seed") > 0;
    const int rc = run_receding(*rh);
    if (rc != 0) throw CLI::RuntimeError(rc);
  });
}

}  // namespace mav::tools
