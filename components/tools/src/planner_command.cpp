#include "planner_command.hpp"

#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "mav_config/config.hpp"
#include "mav_planner/library_io.hpp"
#include "mav_planner/library_plot.hpp"

namespace mav::tools {

namespace {

struct LibraryFlags {
  std::string out;
  std::string png;
  std::string options_file;  // YAML of LibraryOptions keys; empty: the defaults
  bool json = false;
};

int run_library(const LibraryFlags& flags) {
  planner::LibraryOptions options;
  if (!flags.options_file.empty()) options = planner::LibraryOptions::from_config(config::Node::load_file(flags.options_file));
  options.validate();
  const planner::TrajectoryLibrary library = planner::build_library(options);
  planner::save_library(flags.out, library);
  if (!flags.png.empty()) planner::plot_library_png(library, flags.png);
  // Read it back: what the planner node will load, so a file that would be refused is caught here.
  const planner::TrajectoryLibrary loaded = planner::load_library(flags.out);
  if (flags.json) {
    std::cout << nlohmann::ordered_json{{"file", flags.out},
                                        {"png", flags.png},
                                        {"mother_size", loaded.mother_size},
                                        {"trajectories", loaded.size()},
                                        {"length_m", options.length_m},
                                        {"speed_mps", options.speed_mps},
                                        {"kappa_max_per_m", loaded.kappa_max_per_m},
                                        {"min_pairwise_distance_m", loaded.min_pairwise_distance_m},
                                        {"max_reach_m", loaded.max_reach_m}}
                     .dump(2)
              << std::endl;
    return 0;
  }
  std::printf(
      "library: %d of %d trajectories of %.1f m (%d segments x %d curvatures, |kappa| <= %.3f /m at %.1f m/s), "
      "picked by maximum dispersion; min pairwise distance %.3f m, reach %.2f m\nwritten to %s%s%s\n",
      loaded.size(), loaded.mother_size, options.length_m, options.segments, options.choices, loaded.kappa_max_per_m,
      options.speed_mps, loaded.min_pairwise_distance_m, loaded.max_reach_m, flags.out.c_str(),
      flags.png.empty() ? "" : ", plot ", flags.png.c_str());
  return 0;
}

}  // namespace

void register_planner_command(CLI::App& app) {
  CLI::App* planner = app.add_subcommand("planner", "the planner's offline tools");
  planner->require_subcommand(1);
  auto flags = std::make_shared<LibraryFlags>();
  CLI::App* lib = planner->add_subcommand(
      "library", "build the 78-of-2401 maximum-dispersion trajectory library (seed Sec. V-A) and write it");
  lib->add_option("--out", flags->out, "library file to write (the planner's `library:`, e.g. config/planner/library.txt)")
      ->required();
  lib->add_option("--png", flags->png, "top-down plot of the mother set and the picks");
  lib->add_option("--options", flags->options_file,
                  "YAML with library options (speed_mps, max_bank_rad, max_yaw_rate_radps, segments, choices, "
                  "length_m, spacing_m, budget); default: the built-in values")
      ->check(CLI::ExistingFile);
  lib->add_flag("--json", flags->json, "machine-readable summary");
  lib->callback([flags] {
    try {
      const int rc = run_library(*flags);
      if (rc != 0) throw CLI::RuntimeError(rc);
    } catch (const planner::LibraryError& e) {
      std::cerr << e.what() << std::endl;
      throw CLI::RuntimeError(1);
    }
  });
}

}  // namespace mav::tools
