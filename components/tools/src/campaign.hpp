#pragma once
// The seed's Fig. 9 campaign (`mav eval flight --campaign FILE`): for each forest density and
// each planner mode (multi-hypothesis, single, reactive, oracle), several seeded flights of the
// whole system; per cell the autonomous distance per intervention, pooled over its flights.
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace mav::tools {

struct CampaignDensity {
  std::string name;     ///< "low", "high": the chart's category
  std::string mission;  ///< the mission file its flights use (absolute)
};

struct CampaignSpec {
  std::string file;
  std::vector<CampaignDensity> densities;
  std::vector<std::string> modes{"multi", "single", "reactive", "oracle"};
  std::vector<int> seeds;               ///< one flight per seed per cell; seeds not used while tuning
  double distance_per_flight_m = 350.0;  ///< the forest is 420 m long: one crossing per flight
  double min_distance_per_cell_m = 1000.0;
  std::optional<double> speed_mps;      ///< instead of the missions'
  /// Key timing: lockstep (the default: the same flights on a loaded machine as on an idle one)
  /// or realtime.
  bool lockstep = true;

  /// Keys densities (map name -> mission file), modes, seeds, distance_per_flight_m,
  /// min_distance_per_cell_m, speed_mps, timing; unknown keys refused; seeds x distance must reach the
  /// minimum per cell. Throws config::ConfigError naming file, key and what was expected.
  static CampaignSpec load(const std::string& path, const std::string& source_dir);
};

/// One cell's figures, pooled over its flights (summary.json contents).
struct CampaignCell {
  std::string density, mode;
  std::size_t flights = 0;
  double autonomous_m = 0.0;
  std::size_t interventions = 0, contacts = 0;
  /// Autonomous distance / interventions; with none, the distance flown (a lower bound).
  double distance_per_intervention_m = 0.0;
  bool lower_bound = false;
  /// One standard error of it: interventions as a Poisson count k over the distance gives a
  /// relative error of 1 / sqrt(k); 0 with none.
  double standard_error_m = 0.0;
  double mean_speed_mps = 0.0;  ///< over the cell's flights, weighted by time
  bool short_of_minimum = false;  ///< flown less than min_distance_per_cell_m
};

/// Pools `flights` (summary.json objects of one cell).
CampaignCell pool_cell(const std::string& density, const std::string& mode, const std::vector<nlohmann::json>& flights,
                       double min_distance_m);

}  // namespace mav::tools
