#include "mav_planner/planner_bench.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

namespace mav::planner {

TimingStats timing_stats(std::vector<double> v) {
  TimingStats s;
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  s.median_ms = n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
  s.p95_ms = v[std::min(n - 1, static_cast<std::size_t>(std::ceil(0.95 * n)) - 1)];
  s.max_ms = v.back();
  s.mean_ms = std::accumulate(v.begin(), v.end(), 0.0) / n;
  return s;
}

PlannerBenchResult bench_planner(const TrajectoryLibrary& lib, const PlanRequest& req,
                                 const std::vector<std::vector<Eigen::Vector3f>>& maps, double resolution_m,
                                 const PlannerOptions& o, int iterations) {
  if (iterations < 1 || iterations > 1000000) {
    throw std::invalid_argument("bench_planner: iterations " + std::to_string(iterations) + " outside [1, 1000000]");
  }
  PlannerBenchResult r;
  r.iterations = iterations;
  std::vector<double> build, score, total;
  for (int i = 0; i < iterations; ++i) {
    r.last = plan_from_points(lib, req, maps, resolution_m, o);
    build.push_back(r.last.grid_build_ms);
    score.push_back(r.last.scoring_ms);
    total.push_back(r.last.grid_build_ms + r.last.scoring_ms);
  }
  r.trajectories = lib.size();
  r.hypotheses = r.last.hypotheses_used;
  for (int h = 0; h < r.hypotheses; ++h) {
    r.voxels_total += maps[h].size();
    const CollisionGrid g(maps[h], resolution_m, req.pos_w_m, o.grid);
    r.voxels_in_band += g.voxels_used();
    r.grid_cells = g.cells_x() * g.cells_y();
  }
  r.grid_build = timing_stats(build);
  r.scoring = timing_stats(score);
  r.total = timing_stats(total);
  return r;
}

}  // namespace mav::planner
