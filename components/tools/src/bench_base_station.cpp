// `mav bench mapper` and `mav bench planner`: the base station's per-depth-map costs on
// realistic inputs — the direct VO flown through a rendered forest hands its semi-dense depth
// maps to the three OctoMaps (target <= 15 ms per 640x480 frame), and the planner scores its 78
// trajectories against the three maps that flight built (target <= 3 ms). docs/results.md.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "bench_command.hpp"
#include "mav_evaluation/percentiles.hpp"
#include "mav_mapper/multi_hypothesis_map.hpp"
#include "mav_mapper/sim/mapper_bench.hpp"
#include "mav_planner/library_io.hpp"
#include "mav_planner/planner_bench.hpp"
#include "mav_runtime/paths.hpp"

namespace mav::tools {

namespace {

struct MapperBenchFlags {
  mapper::sim::MapperBenchOptions options;
  bool json = false;
};

struct PlannerBenchFlags {
  mapper::sim::DepthCollectOptions collect;
  std::string library_file = "config/planner/library.txt";
  int iterations = 20;
  int every_nth_frame = 5;
  bool single = false;
  bool json = false;
};

nlohmann::ordered_json timing_json(const mapper::sim::TimingSummary& t) {
  return {{"median_ms", t.median_ms}, {"p95_ms", t.p95_ms}, {"max_ms", t.max_ms}};
}

nlohmann::ordered_json run_json(const mapper::sim::MapperBenchRun& r) {
  return {{"frames", r.frames},
          {"width", r.width},
          {"height", r.height},
          {"pixels_median", r.pixels},
          {"rays_median", r.rays},
          {"unique_endpoints_median", r.unique_endpoints},
          {"insert_3_maps", timing_json(r.insert)},
          {"endpoints", timing_json(r.endpoints)},
          {"ray_casting", timing_json(r.raycast)},
          {"tree_updates", timing_json(r.tree_update)},
          {"crop_to_window", timing_json(r.crop)},
          {"occupied_centers_mean", timing_json(r.occupied_centers[0])},
          {"occupied_centers_near", timing_json(r.occupied_centers[1])},
          {"occupied_centers_far", timing_json(r.occupied_centers[2])},
          {"naive_insert_point_cloud_3_maps", timing_json(r.naive_insert)},
          {"naive_frames", r.naive_frames},
          {"leaves_end", r.leaves},
          {"memory_mb_end", r.memory_bytes / 1e6},
          {"memory_mb_peak", r.peak_memory_bytes / 1e6},
          {"occupied_to_true_surface_median_m", r.occupied_surface_distance_m}};
}

void print_timing(const char* name, const mapper::sim::TimingSummary& t) {
  std::printf("  %-30s median %7.2f  p95 %7.2f  max %7.2f ms\n", name, t.median_ms, t.p95_ms, t.max_ms);
}

void print_run(const char* title, const mapper::sim::MapperBenchRun& r) {
  std::printf("%s: %zu frames %dx%d, median %.0f pixels, %.0f rays; unique endpoints mean/near/far %.0f / %.0f / %.0f\n",
              title, r.frames, r.width, r.height, r.pixels, r.rays, r.unique_endpoints[0], r.unique_endpoints[1],
              r.unique_endpoints[2]);
  print_timing("insert into the 3 maps", r.insert);
  print_timing("  endpoints", r.endpoints);
  print_timing("  ray casting", r.raycast);
  print_timing("  tree updates", r.tree_update);
  if (r.naive_frames > 0) print_timing("3x OcTree::insertPointCloud", r.naive_insert);
  print_timing("occupied_centers (mean map)", r.occupied_centers[0]);
  print_timing("crop_to_window", r.crop);
  std::printf("  at the end: leaves %zu / %zu / %zu, memory %.1f MB (peak %.1f MB); occupied voxels to the true "
              "surface, median %.2f / %.2f / %.2f m\n",
              r.leaves[0], r.leaves[1], r.leaves[2], r.memory_bytes / 1e6, r.peak_memory_bytes / 1e6,
              r.occupied_surface_distance_m[0], r.occupied_surface_distance_m[1], r.occupied_surface_distance_m[2]);
}

int run_mapper_bench(const MapperBenchFlags& flags) {
  std::cerr << "rendering a " << flags.options.collect.duration_s << " s forest flight (" << flags.options.collect.forest.preset
            << " density) and running the VO on it, then timing the maps...\n";
  const mapper::sim::MapperBenchResult r = mapper::sim::run_mapper_benchmark(flags.options);
  if (flags.json) {
    std::cout << nlohmann::ordered_json{{"preset", flags.options.collect.forest.preset},
                                        {"duration_s", flags.options.collect.duration_s},
                                        {"budget_ms", mapper::sim::kInsertBudgetMs},
                                        {"within_budget", r.vo_within_budget},
                                        {"vo", run_json(r.vo)},
                                        {"oracle", run_json(r.truth)}}
                     .dump(2)
              << std::endl;
    return 0;
  }
  print_run("VO semi-dense depth", r.vo);
  if (r.truth.frames > 0) print_run("oracle: true depth, every 4th pixel", r.truth);
  std::printf("budget %.0f ms per frame into all three maps: %s\n", mapper::sim::kInsertBudgetMs,
              r.vo_within_budget ? "met" : "NOT met");
  return 0;
}

int run_planner_bench(const PlannerBenchFlags& flags) {
  const std::string file = runtime::source_dir() + "/" + flags.library_file;
  const planner::TrajectoryLibrary library = planner::load_library(file);
  std::cerr << "rendering a " << flags.collect.duration_s << " s forest flight (" << flags.collect.forest.preset
            << " density) and running the VO on it, then mapping it and timing the planner on the maps...\n";
  const std::vector<mapper::DepthFrame> frames = mapper::sim::collect_vo_depth_frames(flags.collect);
  mapper::MultiHypothesisMap maps{mapper::MapperOptions{}};
  planner::PlannerOptions options;
  options.hypotheses = flags.single ? planner::HypothesisUse::kSingle : planner::HypothesisUse::kMulti;
  std::vector<double> build_ms, score_ms, total_ms;
  std::size_t planned = 0, safe = 0, voxels = 0;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    maps.insert(frames[i]);
    if (i % static_cast<std::size_t>(flags.every_nth_frame) != 0) continue;
    const Eigen::Vector3d cam = frames[i].T_world_cam.translation();
    std::vector<std::vector<Eigen::Vector3f>> occupied;
    for (int h = 0; h < mapper::kHypothesisCount; ++h)
      occupied.push_back(maps.occupied_centers(static_cast<mapper::Hypothesis>(h), cam, 7.0, 2.0));
    planner::PlanRequest req;
    req.pos_w_m = cam;
    req.heading_rad = 0.0;  // the flight is straight along +x
    req.goal_w_m = Eigen::Vector3d(420.0, 0.0, cam.z());
    const planner::PlannerBenchResult b =
        planner::bench_planner(library, req, occupied, maps.options().resolution_m, options, flags.iterations);
    build_ms.push_back(b.grid_build.median_ms);
    score_ms.push_back(b.scoring.median_ms);
    total_ms.push_back(b.total.median_ms);
    voxels += b.voxels_total;
    ++planned;
    if (b.last.safe) ++safe;
  }
  if (planned == 0) {
    std::cerr << "mav bench planner: the flight gave no depth map\n";
    return 1;
  }
  const auto stats = [](const std::vector<double>& v) {
    return nlohmann::ordered_json{{"median_ms", evaluation::median(v)}, {"p95_ms", evaluation::percentile(v, 0.95)}};
  };
  const nlohmann::ordered_json j{{"preset", flags.collect.forest.preset},
                                 {"hypotheses", flags.single ? 1 : 3},
                                 {"trajectories", library.size()},
                                 {"replans", planned},
                                 {"iterations_per_replan", flags.iterations},
                                 {"voxels_per_replan_mean", static_cast<double>(voxels) / planned},
                                 {"safe_fraction", static_cast<double>(safe) / planned},
                                 {"grid_build", stats(build_ms)},
                                 {"scoring", stats(score_ms)},
                                 {"total", stats(total_ms)},
                                 {"budget_ms", 3.0}};
  if (flags.json) {
    std::cout << j.dump(2) << std::endl;
    return 0;
  }
  std::printf(
      "planner on the maps of a %s-density VO flight: %zu replans (%d repetitions each), %d trajectories x %d maps, "
      "%.0f occupied voxels per replan, %.0f %% safe\n"
      "  grid build  median %6.3f  p95 %6.3f ms\n  scoring     median %6.3f  p95 %6.3f ms\n"
      "  total       median %6.3f  p95 %6.3f ms   (budget 3 ms: %s)\n",
      flags.collect.forest.preset.c_str(), planned, flags.iterations, library.size(), flags.single ? 1 : 3,
      static_cast<double>(voxels) / planned, 100.0 * safe / planned, evaluation::median(build_ms),
      evaluation::percentile(build_ms, 0.95), evaluation::median(score_ms), evaluation::percentile(score_ms, 0.95),
      evaluation::median(total_ms), evaluation::percentile(total_ms, 0.95),
      evaluation::percentile(total_ms, 0.95) <= 3.0 ? "met" : "NOT met");
  return 0;
}

}  // namespace

void register_base_station_benchmarks(CLI::App& bench) {
  auto m = std::make_shared<MapperBenchFlags>();
  CLI::App* mapper_cmd = bench.add_subcommand(
      "mapper", "one 640x480 semi-dense depth map (the VO on a rendered forest flight) into the three OctoMaps");
  mapper_cmd->add_option("--preset", m->options.collect.forest.preset, "forest density")
      ->check(CLI::IsMember({"high", "low"}))
      ->capture_default_str();
  mapper_cmd->add_option("--duration-s", m->options.collect.duration_s, "flight length, s")
      ->check(CLI::Range(2.0, 600.0))
      ->capture_default_str();
  mapper_cmd->add_flag("--json", m->json, "machine-readable output");
  mapper_cmd->final_callback([m] { throw CLI::RuntimeError(run_mapper_bench(*m)); });

  auto p = std::make_shared<PlannerBenchFlags>();
  CLI::App* planner_cmd = bench.add_subcommand(
      "planner", "score the 78 library trajectories against the three maps of a rendered VO forest flight");
  planner_cmd->add_option("--preset", p->collect.forest.preset, "forest density")
      ->check(CLI::IsMember({"high", "low"}))
      ->capture_default_str();
  planner_cmd->add_option("--duration-s", p->collect.duration_s, "flight length, s")
      ->check(CLI::Range(2.0, 600.0))
      ->capture_default_str();
  planner_cmd->add_option("--iterations", p->iterations, "timed repetitions per replan")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  planner_cmd->add_option("--every", p->every_nth_frame, "replan on every n-th depth map")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  planner_cmd->add_option("--library", p->library_file, "library file, relative to the source tree")->capture_default_str();
  planner_cmd->add_flag("--single", p->single, "the mean map only (single-hypothesis baseline)");
  planner_cmd->add_flag("--json", p->json, "machine-readable output");
  planner_cmd->final_callback([p] { throw CLI::RuntimeError(run_planner_bench(*p)); });
}

}  // namespace mav::tools
