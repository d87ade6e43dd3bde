#include "mav_mapper/sim/mapper_bench.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "mav_direct_vo/sim/vo_flight.hpp"
#include "mav_mapper/multi_hypothesis_map.hpp"

namespace mav::mapper::sim {

namespace {

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  const auto k = std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

TimingSummary summarise(const std::vector<double>& ms) {
  TimingSummary s;
  s.median_ms = percentile(ms, 0.5);
  s.p95_ms = percentile(ms, 0.95);
  s.max_ms = ms.empty() ? 0.0 : *std::max_element(ms.begin(), ms.end());
  return s;
}

template <typename F>
double time_ms(F&& f) {
  const auto t0 = std::chrono::steady_clock::now();
  f();
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

DepthFrame frame_from(const direct_vo::sim::VoDepthSample& s, const Eigen::Isometry3d& T_world_cam) {
  DepthFrame f;
  f.t_ns = s.frame_t_ns;
  f.width = s.inv_depth_per_m.cols;
  f.height = s.inv_depth_per_m.rows;
  f.fx_px = s.camera.fx;
  f.fy_px = s.camera.fy;
  f.cx_px = s.camera.cx;
  f.cy_px = s.camera.cy;
  f.inv_depth_per_m = s.inv_depth_per_m;
  f.inv_depth_var = s.inv_depth_var;
  f.T_world_cam = T_world_cam;
  return f;
}

DepthFrame truth_frame_from(const direct_vo::sim::VoDepthSample& s) {
  DepthFrame f = frame_from(s, s.T_world_keyframe_true);
  const cv::Mat& z = s.keyframe_true_depth_m;
  f.inv_depth_per_m = cv::Mat(z.size(), CV_32FC1, cv::Scalar(0.0f));
  f.inv_depth_var = cv::Mat(z.size(), CV_32FC1, cv::Scalar(0.0f));
  for (int v = 0; v < z.rows; ++v) {
    const float* zr = z.ptr<float>(v);
    float* inv = f.inv_depth_per_m.ptr<float>(v);
    float* var = f.inv_depth_var.ptr<float>(v);
    for (int u = 0; u < z.cols; ++u) {
      if (std::isfinite(zr[u]) && zr[u] > 0.0f) {
        inv[u] = 1.0f / zr[u];
        var[u] = 1e-12f;  // an oracle: the three hypotheses coincide (0 would mean "no estimate")
      }
    }
  }
  return f;
}

double median_of(std::vector<double> v) { return percentile(std::move(v), 0.5); }

}  // namespace

CollectedDepth collect_vo_depth(const DepthCollectOptions& o) {
  direct_vo::sim::VoFlightOptions fo;
  fo.path.kind = sensors::PathKind::kStraight;
  fo.path.duration_s = o.duration_s;
  fo.path.speed_mps = o.speed_mps;
  fo.forest = o.forest;
  fo.frame_rate_hz = o.frame_rate_hz;
  CollectedDepth out;
  fo.on_depth = [&](const direct_vo::sim::VoDepthSample& s) {
    if (s.inv_depth_per_m.empty()) return;
    out.vo.push_back(frame_from(s, o.true_pose ? s.T_world_keyframe_true : s.T_world_keyframe_est));
    if (o.with_truth && !s.keyframe_true_depth_m.empty()) out.truth.push_back(truth_frame_from(s));
  };
  const auto t0 = std::chrono::steady_clock::now();
  direct_vo::sim::run_vo_flight(fo);
  out.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

std::vector<DepthFrame> collect_vo_depth_frames(const DepthCollectOptions& options) {
  return collect_vo_depth(options).vo;
}

MapperBenchRun time_mapper(const std::vector<DepthFrame>& frames, const MapperBenchOptions& o,
                           const MapperOptions& mapper, const world::Forest* forest) {
  MapperBenchRun run;
  MultiHypothesisMap map(mapper);
  std::vector<double> insert_ms, endpoints_ms, raycast_ms, tree_ms, crop_ms, pixels, rays;
  std::array<std::vector<double>, kHypothesisCount> query_ms, unique, free_v, hit_v;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const DepthFrame& f = frames[i];
    const Eigen::Vector3d cam = f.T_world_cam.translation();
    if (o.crop_every_frames > 0 && i % static_cast<std::size_t>(o.crop_every_frames) == 0) {
      crop_ms.push_back(time_ms([&] { map.crop_to_window(cam); }));
    }
    InsertStats st;
    insert_ms.push_back(time_ms([&] { st = map.insert(f); }));
    endpoints_ms.push_back(st.endpoints_ms);
    raycast_ms.push_back(st.raycast_ms);
    tree_ms.push_back(st.tree_update_ms);
    pixels.push_back(static_cast<double>(st.pixels_used));
    rays.push_back(static_cast<double>(st.rays_cast));
    for (Hypothesis h : kAllHypotheses) {
      const auto k = static_cast<std::size_t>(index_of(h));
      unique[k].push_back(static_cast<double>(st.unique_endpoints[k]));
      free_v[k].push_back(static_cast<double>(st.free_voxels[k]));
      hit_v[k].push_back(static_cast<double>(st.hit_voxels[k]));
      std::size_t n = 0;
      query_ms[k].push_back(time_ms([&] { n = map.occupied_centers(h, cam, o.query_half_xy_m, o.query_half_z_m).size(); }));
      run.occupied_in_box[k] = n;
    }
    if (i % 15 == 0 || i + 1 == frames.size()) run.peak_memory_bytes = std::max(run.peak_memory_bytes, map.memory_bytes());
  }
  run.frames = frames.size();
  if (!frames.empty()) {
    run.width = frames.front().width;
    run.height = frames.front().height;
  }
  run.insert = summarise(insert_ms);
  run.endpoints = summarise(endpoints_ms);
  run.raycast = summarise(raycast_ms);
  run.tree_update = summarise(tree_ms);
  run.crop = summarise(crop_ms);
  run.pixels = median_of(pixels);
  run.rays = median_of(rays);
  for (std::size_t k = 0; k < kHypothesisCount; ++k) {
    run.occupied_centers[k] = summarise(query_ms[k]);
    run.unique_endpoints[k] = median_of(unique[k]);
    run.free_voxels[k] = median_of(free_v[k]);
    run.hit_voxels[k] = median_of(hit_v[k]);
    run.leaves[k] = map.leaf_count(static_cast<Hypothesis>(k));
    if (forest != nullptr && !frames.empty()) {
      std::vector<double> d;
      for (const Eigen::Vector3f& p : map.occupied_centers(static_cast<Hypothesis>(k), frames.back().T_world_cam.translation(),
                                                           o.query_half_xy_m, o.query_half_z_m)) {
        d.push_back(std::abs(forest->nearest_obstacle(p.cast<double>()).distance_m));
      }
      run.occupied_surface_distance_m[k] = median_of(std::move(d));
    }
  }
  run.memory_bytes = map.memory_bytes();
  run.peak_memory_bytes = std::max(run.peak_memory_bytes, run.memory_bytes);
  return run;
}

TimingSummary time_naive_octomap(const std::vector<DepthFrame>& frames, const MapperOptions& m,
                                 std::size_t max_frames) {
  std::array<octomap::OcTree, kHypothesisCount> trees{octomap::OcTree(m.resolution_m), octomap::OcTree(m.resolution_m),
                                                      octomap::OcTree(m.resolution_m)};
  std::vector<double> ms;
  for (std::size_t i = 0; i < frames.size() && i < max_frames; ++i) {
    const DepthFrame& f = frames[i];
    std::array<octomap::Pointcloud, kHypothesisCount> clouds;
    for (int v = 0; v < f.height; v += m.pixel_stride) {
      for (int u = 0; u < f.width; u += m.pixel_stride) {
        const float mu = f.inv_depth_per_m.at<float>(v, u), var = f.inv_depth_var.at<float>(v, u);
        if (!(mu > 0.0f) || !(var > 0.0f) || !std::isfinite(mu) || !std::isfinite(var)) continue;
        const double s = std::sqrt(static_cast<double>(var));
        const double z[3] = {1.0 / mu, 1.0 / (mu + s), mu - s > 0.0 ? 1.0 / (mu - s) : 2.0 * m.max_range_m};
        const Eigen::Vector3d ray((u - f.cx_px) / f.fx_px, (v - f.cy_px) / f.fy_px, 1.0);
        for (std::size_t h = 0; h < kHypothesisCount; ++h) {
          const Eigen::Vector3d p = f.T_world_cam * (z[h] * ray);
          clouds[h].push_back(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z()));
        }
      }
    }
    const Eigen::Vector3d c = f.T_world_cam.translation();
    const octomap::point3d origin(static_cast<float>(c.x()), static_cast<float>(c.y()), static_cast<float>(c.z()));
    ms.push_back(time_ms([&] {
      for (std::size_t h = 0; h < kHypothesisCount; ++h) trees[h].insertPointCloud(clouds[h], origin, m.max_range_m);
    }));
  }
  return summarise(ms);
}

MapperBenchResult run_mapper_benchmark(const MapperBenchOptions& o) {
  MapperBenchResult res;
  DepthCollectOptions c = o.collect;
  c.with_truth = o.with_truth;
  const CollectedDepth d = collect_vo_depth(c);
  res.collect_wall_s = d.wall_s;
  const world::Forest forest = world::generate_forest(c.forest);
  res.vo = time_mapper(d.vo, o, o.mapper, &forest);
  if (o.naive_frames > 0) {
    res.vo.naive_insert = time_naive_octomap(d.vo, o.mapper, static_cast<std::size_t>(o.naive_frames));
    res.vo.naive_frames = std::min(d.vo.size(), static_cast<std::size_t>(o.naive_frames));
  }
  if (o.with_truth) {
    MapperOptions m = o.mapper;
    m.pixel_stride = o.truth_pixel_stride;
    res.truth = time_mapper(d.truth, o, m, &forest);
  }
  res.vo_within_budget = res.vo.frames > 0 && res.vo.insert.median_ms <= kInsertBudgetMs;
  return res;
}

}  // namespace mav::mapper::sim
