// Prints the mapper benchmark's figures for one rendered forest flight (not a test).
// Usage: mapper_bench_probe [high|low] [duration_s] [stride_for_vo]
#include <cstdio>
#include <cstdlib>
#include <string>

#include "mav_mapper/sim/mapper_bench.hpp"

namespace {

void print(const char* name, const mav::mapper::sim::TimingSummary& t) {
  std::printf("  %-22s median %7.2f  p95 %7.2f  max %7.2f ms\n", name, t.median_ms, t.p95_ms, t.max_ms);
}

void print_run(const char* title, const mav::mapper::sim::MapperBenchRun& r) {
  std::printf("%s: %zu frames %dx%d, median pixels %.0f, rays %.0f\n", title, r.frames, r.width, r.height, r.pixels,
              r.rays);
  std::printf("  unique endpoints mean/near/far %.0f / %.0f / %.0f; free voxels %.0f / %.0f / %.0f; hits %.0f / %.0f / %.0f\n",
              r.unique_endpoints[0], r.unique_endpoints[1], r.unique_endpoints[2], r.free_voxels[0], r.free_voxels[1],
              r.free_voxels[2], r.hit_voxels[0], r.hit_voxels[1], r.hit_voxels[2]);
  print("insert (3 maps)", r.insert);
  print("  endpoints", r.endpoints);
  print("  ray casting", r.raycast);
  print("  tree updates", r.tree_update);
  if (r.naive_frames > 0) {
    std::printf("  baseline, 3x OcTree::insertPointCloud(maxrange) on the first %zu frames:\n", r.naive_frames);
    print("naive insert (3 maps)", r.naive_insert);
  }
  print("occupied_centers mean", r.occupied_centers[0]);
  print("occupied_centers near", r.occupied_centers[1]);
  print("occupied_centers far", r.occupied_centers[2]);
  print("crop_to_window", r.crop);
  std::printf("  end: leaves %zu / %zu / %zu, occupied in box %zu / %zu / %zu, memory %.1f MB (peak %.1f MB)\n",
              r.leaves[0], r.leaves[1], r.leaves[2], r.occupied_in_box[0], r.occupied_in_box[1], r.occupied_in_box[2],
              r.memory_bytes / 1e6, r.peak_memory_bytes / 1e6);
  std::printf("  occupied voxel centre to nearest true surface, median: %.2f / %.2f / %.2f m\n",
              r.occupied_surface_distance_m[0], r.occupied_surface_distance_m[1], r.occupied_surface_distance_m[2]);
}

}  // namespace

int main(int argc, char** argv) {
  mav::mapper::sim::MapperBenchOptions o;
  o.collect.forest.preset = argc > 1 ? argv[1] : "high";
  if (argc > 2) o.collect.duration_s = std::atof(argv[2]);
  if (argc > 3) o.mapper.pixel_stride = std::atoi(argv[3]);
  const mav::mapper::sim::MapperBenchResult r = mav::mapper::sim::run_mapper_benchmark(o);
  std::printf("forest %s, %.1f s at %.1f m/s; collecting (render + VO) took %.1f s\n", o.collect.forest.preset.c_str(),
              o.collect.duration_s, o.collect.speed_mps, r.collect_wall_s);
  print_run("VO semi-dense", r.vo);
  print_run("oracle true depth", r.truth);
  std::printf("budget %.0f ms per 640x480 frame (3 maps): %s\n", mav::mapper::sim::kInsertBudgetMs,
              r.vo_within_budget ? "met" : "NOT met");
  return 0;
}
