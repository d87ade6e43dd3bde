#pragma once
// The files of one mission flight, written into its output folder: the world (with the
// mission's seed), the simulator's and the sensors' configs (that world, the mission's wind,
// the safety pilot on), the planner's config (goal, speed) and a deploy file of every host with
// the mode passed to the mapper and the planner. Each is the shipped config with the mission's
// changes, so a flight can be re-run by hand with `mav launch <out>/deploy.yaml`.
#include <string>

#include "mission_spec.hpp"

namespace mav::tools {

struct FlightFiles {
  std::string deploy, world, sim, sensors, planner;
};

/// Throws std::runtime_error naming the file when one cannot be read or written.
FlightFiles write_flight_files(const MissionSpec& mission, const std::string& source_dir, const std::string& out_dir,
                               int domain_id);

}  // namespace mav::tools
