// `mav eval wind`: the learned model's one-step predictions on a windy flight log, without
// (seed Eq. 7) and with (Eq. 9) the online wind bias, replayed through the same WindEstimator the
// controller runs in flight; per-state mean errors (Fig. 8b) and the error series (Fig. 8c).
#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <nlohmann/json.hpp>

#include "config_path.hpp"
#include "controller_commands.hpp"
#include "mav_controller/flight_log.hpp"
#include "mav_controller/linear_model.hpp"
#include "mav_controller/wind_estimator.hpp"
#include "mav_evaluation/charts.hpp"
#include "mav_files/atomic_file.hpp"

namespace mav::tools {

namespace {

using controller::kStateDim;
using controller::StateVector;

struct EvalWindFlags {
  std::string log;
  std::string model = "config/controller/model.yaml";
  controller::WindEstimatorOptions wind;
  std::string out;
  bool json = false;
};

struct Row {
  double t_s = 0.0;
  StateVector error_original = StateVector::Zero();
  StateVector error_corrected = StateVector::Zero();
  bool applied = false;
};

nlohmann::ordered_json per_state(const StateVector& v) {
  nlohmann::ordered_json j;
  for (int i = 0; i < kStateDim; ++i) j[controller::state_name(i)] = v(i);
  return j;
}

void write_plots(const EvalWindFlags& flags, const std::vector<Row>& rows, const StateVector& mean_abs_original,
                 const StateVector& mean_abs_corrected) {
  std::filesystem::create_directories(flags.out);
  // Fig. 8b: mean absolute one-step error per state, original vs corrected.
  evaluation::BarChart bars;
  bars.title = "one-step prediction error in wind (seed Fig. 8b)";
  bars.y_label = "mean |error| per step (m, m/s)";
  evaluation::BarSeries orig{"original model (Eq. 7)", {}}, corr{"wind-corrected (Eq. 9)", {}};
  for (int i = 0; i < 4; ++i) {
    bars.categories.push_back(controller::state_name(i));
    orig.values.push_back(mean_abs_original(i));
    corr.values.push_back(mean_abs_corrected(i));
  }
  bars.series = {orig, corr};
  evaluation::write_png(flags.out + "/wind_mean_error.png", evaluation::draw_bar_chart(bars));
  // Fig. 8c: the velocity errors over time.
  for (const int i : {controller::kVx, controller::kVy}) {
    evaluation::LinePlot plot;
    plot.title = std::string("one-step error of ") + controller::state_name(i) + " (seed Fig. 8c)";
    plot.x_label = "t [s]";
    plot.y_label = std::string("error of ") + controller::state_name(i);
    evaluation::LineSeries o, c;
    o.name = "original";
    c.name = "wind-corrected";
    o.thickness_px = c.thickness_px = 1;
    for (const Row& r : rows) {
      o.x.push_back(r.t_s);
      o.y.push_back(r.error_original(i));
      c.x.push_back(r.t_s);
      c.y.push_back(r.error_corrected(i));
    }
    plot.series = {o, c};
    evaluation::write_png(flags.out + "/wind_error_" + controller::state_name(i) + ".png",
                          evaluation::draw_line_plot(plot, cv::Size(1200, 450)));
  }
  std::ostringstream csv;
  csv << "t_s";
  for (const char* p : {"err_orig_", "err_corr_"}) {
    for (int i = 0; i < kStateDim; ++i) csv << ',' << p << controller::state_name(i);
  }
  csv << ",applied\n";
  for (const Row& r : rows) {
    csv << r.t_s;
    for (int i = 0; i < kStateDim; ++i) csv << ',' << r.error_original(i);
    for (int i = 0; i < kStateDim; ++i) csv << ',' << r.error_corrected(i);
    csv << ',' << (r.applied ? 1 : 0) << '\n';
  }
  files::write_file_atomically(flags.out + "/wind_eval.csv", csv.str());
}

int run_eval_wind(const EvalWindFlags& flags) {
  const controller::LinearModel model = controller::LinearModel::load_yaml(resolve_config_path(flags.model));
  const auto log = controller::read_flight_log_csv(flags.log);
  controller::WindEstimator estimator(model, flags.wind);
  const auto dt_ns = static_cast<std::int64_t>(std::llround(model.dt_s * 1e9));
  StateVector weight = StateVector::Zero();
  for (int i = 0; i < 4; ++i) weight(i) = 1.0 / std::sqrt(model.calm_error.variance(i));

  std::vector<Row> rows;
  std::size_t better = 0, applied = 0, gaps = 0;
  StateVector better_per_state = StateVector::Zero(), mean_original = StateVector::Zero(),
              mean_corrected = StateVector::Zero(), mean_abs_original = StateVector::Zero(),
              mean_abs_corrected = StateVector::Zero();
  for (std::size_t k = 0; k + 1 < log.size(); ++k) {
    if (log[k + 1].t_ns - log[k].t_ns != dt_ns) {
      ++gaps;
      estimator.reset();  // a gap breaks the window of consecutive errors
      continue;
    }
    // The bias known before this transition predicts it (what the controller flew with).
    const controller::WindEstimateOut before = estimator.estimate();
    Row r;
    r.t_s = 1e-9 * static_cast<double>(log[k].t_ns - log.front().t_ns);
    r.error_original = model.one_step_error(log[k].x, log[k].u, log[k + 1].x);
    r.error_corrected = r.error_original - before.applied_bias();
    r.applied = before.applied;
    estimator.update(log[k + 1].t_ns, log[k].x, log[k].u, log[k + 1].x);
    if (r.error_corrected.cwiseProduct(weight).norm() < r.error_original.cwiseProduct(weight).norm()) ++better;
    if (r.applied) ++applied;
    for (int i = 0; i < kStateDim; ++i) {
      if (std::abs(r.error_corrected(i)) < std::abs(r.error_original(i))) better_per_state(i) += 1.0;
    }
    mean_original += r.error_original;
    mean_corrected += r.error_corrected;
    mean_abs_original += r.error_original.cwiseAbs();
    mean_abs_corrected += r.error_corrected.cwiseAbs();
    rows.push_back(r);
  }
  if (rows.empty()) {
    std::cerr << "mav eval wind: " << flags.log << " has no consecutive samples " << model.dt_s
              << " s apart (the model's step)\n";
    return 2;
  }
  const double n = static_cast<double>(rows.size());
  mean_original /= n;
  mean_corrected /= n;
  mean_abs_original /= n;
  mean_abs_corrected /= n;
  better_per_state /= n;
  const double fraction_better = static_cast<double>(better) / n;
  if (!flags.out.empty()) write_plots(flags, rows, mean_abs_original, mean_abs_corrected);
  if (flags.json) {
    std::cout << nlohmann::ordered_json{{"log", flags.log},
                                        {"model", flags.model},
                                        {"samples", rows.size()},
                                        {"gaps", gaps},
                                        {"fraction_better", fraction_better},
                                        {"fraction_bias_applied", static_cast<double>(applied) / n},
                                        {"mean_error_original", per_state(mean_original)},
                                        {"mean_error_corrected", per_state(mean_corrected)},
                                        {"mean_abs_error_original", per_state(mean_abs_original)},
                                        {"mean_abs_error_corrected", per_state(mean_abs_corrected)},
                                        {"fraction_better_per_state", per_state(better_per_state)}}
                     .dump(2)
              << std::endl;
    return 0;
  }
  std::printf("one-step predictions on %zu samples of %s (bias applied on %.1f %%)\n", rows.size(), flags.log.c_str(),
              100.0 * applied / n);
  std::printf("state     mean err original  mean err corrected  better\n");
  for (int i = 0; i < kStateDim; ++i) {
    std::printf("%-9s %+.5f           %+.5f            %.1f %%\n", controller::state_name(i), mean_original(i),
                mean_corrected(i), 100.0 * better_per_state(i));
  }
  std::printf("the corrected model predicts better on %.1f %% of samples (seed: ~70 %%)\n", 100.0 * fraction_better);
  return 0;
}

}  // namespace

void add_eval_wind_command(CLI::App& eval) {
  auto flags = std::make_shared<EvalWindFlags>();
  CLI::App* cmd = eval.add_subcommand(
      "wind", "wind-bias correction (seed Eq. 9) of the learned model's predictions on a windy flight log");
  cmd->add_option("--log", flags->log, "flight log CSV of a windy flight (mav mission course --log, or a flight's)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--model", flags->model, "learned model YAML")->capture_default_str();
  cmd->add_option("--window", flags->wind.window_size, "N, the errors the bias is averaged over")
      ->check(CLI::Range(2, 100000))
      ->capture_default_str();
  cmd->add_option("--variance-ratio", flags->wind.variance_ratio_max,
                  "apply the bias while the window variance is at most this times the calm one")
      ->check(CLI::Range(0.0, 1e6))
      ->capture_default_str();
  cmd->add_option("--out", flags->out, "folder for the Fig. 8b/8c plots and the series CSV");
  cmd->add_flag("--json", flags->json, "machine-readable summary");
  cmd->callback([flags] {
    const int rc = run_eval_wind(*flags);
    if (rc != 0) throw CLI::RuntimeError(rc);
  });
}

}  // namespace mav::tools
