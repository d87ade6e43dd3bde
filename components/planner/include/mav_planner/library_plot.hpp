#pragma once
// A top-down picture of the trajectory library (seed Fig. 2-style): the whole mother set in light
// grey, the budgeted picks in colour (hue by pick order), a metre grid and a 1 m scale bar.
// Forward (+x) points up the image and left (+y) to the left, as seen from above.
#include <string>

#include "mav_planner/library.hpp"

namespace mav::planner {

struct LibraryPlotOptions {
  /// Image side, px (square image).
  int size_px = 900;
  /// Empty border around the trajectories' extent, m.
  double margin_m = 0.5;
  /// Draw the mother set behind the picks.
  bool show_mother_set = true;
  /// Line width of the picks, px.
  int pick_thickness_px = 2;
};

/// Renders the library and writes it as PNG to `png_path`. Throws std::invalid_argument for bad
/// options and std::runtime_error naming the path when the image cannot be written.
void plot_library_png(const TrajectoryLibrary& library, const std::string& png_path,
                      const LibraryPlotOptions& options = {});

}  // namespace mav::planner
