#pragma once
// The controller's offline commands: `mav sysid` (seed Eq. 8), `mav mission excite|course`
// (simulated flights in-process, DDS-free: the training flight and the fixed course), and
// `mav eval wind` (seed Eq. 9, Fig. 8b/8c).
#include <CLI/CLI.hpp>

namespace mav::tools {

void register_sysid_command(CLI::App& app);
void register_mission_command(CLI::App& app);
void add_eval_wind_command(CLI::App& eval);
/// `mav fly course`: the fixed course as a live trajectory (DDS), in place of the planner.
void register_fly_command(CLI::App& app);
/// `mav fly --mission FILE ...` on the `fly` command itself: the whole system flies a mission
/// (mission_flight.cpp).
void add_fly_mission_options(CLI::App& fly);

}  // namespace mav::tools
