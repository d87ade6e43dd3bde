#pragma once
// Timing of the camera renderer: N frames of a forward camera flying a straight line through
// a generated forest, rendered one after the other on the calling thread (one core: the
// shading's thread pool is off unless the options turn it on).
#include <cstddef>
#include <cstdint>
#include <string>

#include "mav_world/pinhole_camera.hpp"
#include "mav_world/render_options.hpp"

namespace mav::world {

struct RenderBenchOptions {
  std::size_t frames = 300;
  /// Rendered before the clock starts (caches, first-touch of the buffers).
  std::size_t warmup_frames = 10;
  PinholeCamera camera = PinholeCamera::front_640x480();
  /// Forest preset (ForestOptions::preset) and seed.
  std::string preset = "high";
  std::uint64_t seed = 1;
  /// The path: from the forest's start point along +x at this speed, sampled at the frame
  /// rate, at this height above the z = 0 datum. It is straight and does not avoid trees, so
  /// now and then the camera passes through a trunk (whose inside is not drawn).
  double speed_mps = 1.5;
  double frame_rate_hz = 15.0;
  double height_m = 1.5;
  /// Rendering as the simulator would: light pixel noise and the lens blur.
  RenderOptions render = [] {
    RenderOptions r;
    r.noise_sigma = 2.0;
    r.multithreaded = false;
    return r;
  }();

  void validate() const;
};

struct RenderBenchResult {
  std::size_t frames = 0;
  double ms_per_frame = 0.0;  ///< mean wall time
  double fps = 0.0;           ///< 1000 / ms_per_frame
  int width = 0;
  int height = 0;
  std::size_t trees = 0;  ///< in the whole forest
  double ms_min_frame = 0.0;
  double ms_max_frame = 0.0;
  /// Mean CPU time of the rendering thread per frame: unlike wall time it leaves out the
  /// time the thread waited for the core, so on a shared machine it shows what an idle core
  /// would give (NaN where the platform has no per-thread clock).
  double cpu_ms_per_frame = 0.0;
  double visible_trees_mean = 0.0;
};

/// Generates the forest (not timed), then renders and times the frames.
RenderBenchResult bench_render(const RenderBenchOptions& options);

}  // namespace mav::world
