#pragma once
// `mav eval ...`: offline evaluations of the flight software's libraries against ground truth
// (datasets exported from the simulator, or public EuRoC / TUM sequences).
#include <CLI/CLI.hpp>

namespace mav::tools {

void register_eval_command(CLI::App& app);

// One per evaluation, each in its own file.
void add_eval_imu_command(CLI::App& eval);
void add_eval_vo_command(CLI::App& eval);
void add_eval_estimator_command(CLI::App& eval);
void add_eval_flight_command(CLI::App& eval);
void add_eval_faults_command(CLI::App& eval);

}  // namespace mav::tools
