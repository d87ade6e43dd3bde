// Timing of the planner's replan on synthetic forests (vertical trunks as voxel columns, 50 trees
// in the 12 x 12 m box, three hypotheses): the grid build, the scoring of the 78 trajectories on
// three maps, and both together (what the node does per depth map). Also the library build.
//   build/bin/mav_planner_bench [--benchmark_filter=...]
#include <benchmark/benchmark.h>

#include "mav_planner/planner.hpp"
#include "mav_planner/synthetic_forest.hpp"

namespace mav::planner {
namespace {

struct Scene {
  TrajectoryLibrary library = build_library(LibraryOptions{});
  PlannerOptions options;
  PlanRequest request;
  std::vector<std::vector<Eigen::Vector3f>> maps;
  Scene() {
    request.pos_w_m = {0.0, 0.0, 1.5};
    request.goal_w_m = {30.0, 0.0, 1.5};
    maps = make_synthetic_forest(SyntheticForestOptions{}, request.pos_w_m);
  }
};

const Scene& scene() {
  static const Scene s;
  return s;
}

std::vector<CollisionGrid> grids(const Scene& s) {
  std::vector<CollisionGrid> g;
  for (const auto& m : s.maps) g.emplace_back(m, 0.2, s.request.pos_w_m, s.options.grid);
  return g;
}

void BM_BuildThreeGrids(benchmark::State& state) {
  const Scene& s = scene();
  for (auto _ : state) benchmark::DoNotOptimize(grids(s));
  state.counters["voxels_per_map"] = static_cast<double>(s.maps[0].size());
}
BENCHMARK(BM_BuildThreeGrids)->Unit(benchmark::kMillisecond);

void BM_Score78x3(benchmark::State& state) {
  const Scene& s = scene();
  const std::vector<CollisionGrid> g = grids(s);
  int safe = 0;
  for (auto _ : state) {
    const PlanResult r = plan(s.library, s.request, g, s.options);
    safe += r.safe ? 1 : 0;
    benchmark::DoNotOptimize(r);
  }
  state.counters["safe"] = safe > 0 ? 1.0 : 0.0;
}
BENCHMARK(BM_Score78x3)->Unit(benchmark::kMillisecond);

void BM_Replan78x3(benchmark::State& state) {
  const Scene& s = scene();
  for (auto _ : state) benchmark::DoNotOptimize(plan_from_points(s.library, s.request, s.maps, 0.2, s.options));
}
BENCHMARK(BM_Replan78x3)->Unit(benchmark::kMillisecond);

void BM_BuildLibrary(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(build_library(LibraryOptions{}));
}
BENCHMARK(BM_BuildLibrary)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace mav::planner

BENCHMARK_MAIN();
