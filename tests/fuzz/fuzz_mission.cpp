// Harness: mission files (config/missions/*.yaml, `mav fly --mission`) and campaign files
// (config/campaigns/*.yaml, `mav eval flight --campaign`) through their loaders in the tools
// (components/tools/src/mission_spec.cpp and campaign.cpp, compiled into this harness). The
// first byte picks the loader: even MissionSpec::load, odd CampaignSpec::load; the rest is the
// file. Each must return or throw ConfigError (a LibraryError for a planner library that does
// not parse is the library's own documented refusal).
//
// Relative paths resolve against a scratch source tree: the world and mission files the
// committed configs name exist there (their contents are not read by these loaders), and the
// planner libraries are small ones built here, so that reading one costs microseconds, not the
// 2401-trajectory flight library's milliseconds.
#include <filesystem>
#include <string>

#include "campaign.hpp"
#include "fuzz_support.hpp"
#include "mav_config/config.hpp"
#include "mav_planner/library.hpp"
#include "mav_planner/library_io.hpp"
#include "mission_spec.hpp"

namespace {

std::string make_source_tree() {
  const std::filesystem::path root = mav::fuzz::scratch_dir() / "src";
  for (const char* d : {"config/world", "config/missions", "config/planner"})
    std::filesystem::create_directories(root / d);
  for (const char* f : {"forest_low.yaml", "forest_high.yaml", "forest_very_high.yaml"})
    mav::fuzz::write_scratch_file(std::string("src/config/world/") + f, "density_per_m2: 0.05\n");
  for (const char* f : {"demo.yaml", "low_density.yaml", "high_density.yaml", "high_density_3mps.yaml",
                        "very_high_density_3mps.yaml"})
    mav::fuzz::write_scratch_file(std::string("src/config/missions/") + f, "world: config/world/forest_low.yaml\n");
  mav::planner::LibraryOptions small;
  small.segments = 2;
  small.choices = 3;
  small.length_m = 1.0;
  small.spacing_m = 0.25;
  small.budget = 4;
  mav::planner::save_library((root / "config/planner/library.txt").string(), mav::planner::build_library(small));
  small.speed_mps = 3.0;
  mav::planner::save_library((root / "config/planner/library_3mps.txt").string(), mav::planner::build_library(small));
  return root.string();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string source_dir = make_source_tree();
  mav::fuzz::Input in{data, size};
  const bool campaign = (in.take_byte() & 1) != 0;
  const std::string path = mav::fuzz::write_scratch_file(campaign ? "campaign.yaml" : "mission.yaml", in.data, in.size);
  try {
    if (campaign) {
      (void)mav::tools::CampaignSpec::load(path, source_dir);
    } else {
      const mav::tools::MissionSpec m = mav::tools::MissionSpec::load(path, source_dir);
      (void)m.effective_time_limit_s();
    }
  } catch (const mav::config::ConfigError&) {
  } catch (const mav::planner::LibraryError&) {
  }
  return 0;
}
