#pragma once
// `mav planner library`: builds the planner's maximum-dispersion trajectory library (seed
// Sec. V-A: 78 of 2401), writes the file the planner node loads, and plots it.
#include <CLI/CLI.hpp>

namespace mav::tools {

void register_planner_command(CLI::App& app);

}  // namespace mav::tools
