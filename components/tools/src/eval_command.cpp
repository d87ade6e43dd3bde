#include "eval_command.hpp"

#include "controller_commands.hpp"

namespace mav::tools {

void register_eval_command(CLI::App& app) {
  CLI::App* eval = app.add_subcommand("eval", "offline evaluations against ground truth (figures for docs/results.md)");
  eval->require_subcommand(1);
  add_eval_imu_command(*eval);
  add_eval_vo_command(*eval);
  add_eval_estimator_command(*eval);
  add_eval_wind_command(*eval);
  add_eval_flight_command(*eval);
  add_eval_faults_command(*eval);
}

}  // namespace mav::tools
