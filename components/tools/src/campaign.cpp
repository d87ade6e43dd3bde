#include "campaign.hpp"

#include <cmath>
#include <filesystem>

#include "mav_config/config.hpp"

namespace mav::tools {

CampaignSpec CampaignSpec::load(const std::string& path, const std::string& source_dir) {
  const config::Node n = config::Node::load_file(path);
  n.reject_unknown_keys({"densities", "modes", "seeds", "distance_per_flight_m", "min_distance_per_cell_m", "speed_mps",
                        "timing"});
  CampaignSpec c;
  c.file = path;
  const config::Node d = n.child("densities");
  if (!d.is_map() || d.size() == 0) n.fail("densities", "a map of density name -> mission file, e.g. {high: config/missions/high_density.yaml}");
  for (const std::string& name : d.keys()) {
    std::string mission = d.require_string(name);
    if (std::filesystem::path(mission).is_relative())
      mission = (std::filesystem::path(source_dir) / mission).lexically_normal().string();
    // The error_code form: a name the file system refuses (too long, say) is "no such file",
    // not a filesystem_error out of a config loader (found by fuzz_mission).
    std::error_code ec;
    if (!std::filesystem::exists(mission, ec)) d.fail(name, "an existing mission file", mission);
    c.densities.push_back({name, mission});
  }
  c.modes = n.get_string_list("modes", c.modes);
  for (const std::string& m : c.modes) {
    if (m != "multi" && m != "single" && m != "reactive" && m != "oracle")
      n.fail("modes", "a list of multi|single|reactive|oracle", m);
  }
  if (c.modes.empty()) n.fail("modes", "at least one of multi|single|reactive|oracle");
  const config::Node s = n.child("seeds");
  if (!s.is_sequence() || s.size() == 0) n.fail("seeds", "a non-empty list of integer seeds");
  for (std::size_t i = 0; i < s.size(); ++i) {
    const std::string text = s.at(i).as_string();
    try {
      std::size_t used = 0;
      const long v = std::stol(text, &used);
      if (used != text.size() || v < 0 || v > 1'000'000'000) throw std::invalid_argument(text);
      c.seeds.push_back(static_cast<int>(v));
    } catch (const std::exception&) {
      n.fail("seeds", "integers in [0, 1e9]", text);
    }
  }
  c.distance_per_flight_m = n.get_double("distance_per_flight_m", c.distance_per_flight_m, {1.0, 1e6});
  c.min_distance_per_cell_m = n.get_double("min_distance_per_cell_m", c.min_distance_per_cell_m, {0.0, 1e7});
  if (n.has("speed_mps")) c.speed_mps = n.get_double("speed_mps", 1.5, {0.2, 3.0});
  c.lockstep = n.get_enum("timing", c.lockstep ? "lockstep" : "realtime", {"lockstep", "realtime"}) == "lockstep";
  if (c.distance_per_flight_m * static_cast<double>(c.seeds.size()) < c.min_distance_per_cell_m) {
    n.fail("seeds", "enough seeds that seeds x distance_per_flight_m reaches min_distance_per_cell_m (" +
                        config::format_number(c.min_distance_per_cell_m) + " m)",
           std::to_string(c.seeds.size()) + " seeds x " + config::format_number(c.distance_per_flight_m) + " m");
  }
  return c;
}

CampaignCell pool_cell(const std::string& density, const std::string& mode, const std::vector<nlohmann::json>& flights,
                       double min_distance_m) {
  CampaignCell c;
  c.density = density;
  c.mode = mode;
  double distance = 0.0, time_s = 0.0;
  for (const nlohmann::json& f : flights) {
    ++c.flights;
    c.autonomous_m += f.value("autonomous_distance_m", 0.0);
    c.interventions += f.value("interventions", std::size_t{0});
    c.contacts += f.value("contacts", std::size_t{0});
    distance += f.value("distance_m", 0.0);
    time_s += f.value("sim_time_s", 0.0);
  }
  c.lower_bound = c.interventions == 0;
  c.distance_per_intervention_m = c.lower_bound ? c.autonomous_m : c.autonomous_m / static_cast<double>(c.interventions);
  c.standard_error_m = c.lower_bound ? 0.0 : c.distance_per_intervention_m / std::sqrt(static_cast<double>(c.interventions));
  c.mean_speed_mps = time_s > 0.0 ? distance / time_s : 0.0;
  c.short_of_minimum = c.autonomous_m < min_distance_m;
  return c;
}

}  // namespace mav::tools
