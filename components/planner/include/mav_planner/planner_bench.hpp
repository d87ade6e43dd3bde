#pragma once
// Timing of one replan the way the node does it (the lead's `mav bench planner`): build the
// collision grids of the hypotheses in use from occupied voxel centres, then score the whole
// library on them (plan_from_points). Repeated `iterations` times on the same input; the
// statistics are over the repetitions. Timings are wall-clock (steady_clock) on the calling
// thread; they are for reports, never for tests.
#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "mav_planner/planner.hpp"

namespace mav::planner {

struct TimingStats {
  double median_ms = 0.0;
  double p95_ms = 0.0;
  double max_ms = 0.0;
  double mean_ms = 0.0;
};

struct PlannerBenchResult {
  int iterations = 0;
  int trajectories = 0;
  int hypotheses = 0;
  std::size_t voxels_total = 0;     ///< over the maps in use
  std::size_t voxels_in_band = 0;   ///< of those, inside the grid and within the cap of the plane
  int grid_cells = 0;               ///< per grid
  TimingStats grid_build;
  TimingStats scoring;
  TimingStats total;                ///< grid build + scoring
  PlanResult last;                  ///< the last repetition's result
};

/// Statistics of a sorted-on-demand sample (median, 95th percentile by nearest rank, max, mean).
TimingStats timing_stats(std::vector<double> samples_ms);

/// Throws std::invalid_argument for iterations outside [1, 1e6] and what plan_from_points throws.
PlannerBenchResult bench_planner(const TrajectoryLibrary& library, const PlanRequest& request,
                                 const std::vector<std::vector<Eigen::Vector3f>>& occupied_w_m, double resolution_m,
                                 const PlannerOptions& options, int iterations);

}  // namespace mav::planner
