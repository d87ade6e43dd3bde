// Accuracy and timing of the semi-dense map on a rendered forest flight with true poses:
//   semidense_forest_eval [--width 640] [--duration 1.5] [--keyframe-every 5] [--repeat 5] ...
// Prints coverage, depth RMSE in [1,5] and [5,10] m, median relative error within 10 m, and the
// mean thread-CPU time per frame of observe(), regularize() and propagate_to_new_keyframe()
// (one thread; the best of --repeat identical runs over the same rendered frames, so other
// processes on the machine inflate it as little as possible).
// --diag prints an error breakdown (depth-edge pixels, too near / too far), --png writes the
// keyframe with good (green), too near (red) and too far (blue) estimates, 20 % error limit.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cstdio>
#include <string>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "../tests/forest_sequence.hpp"
#include "mav_world/top_down.hpp"

namespace {

namespace st = mav::semidense::testing;

/// True depth of (x, y) with +inf (sky) as 1000 m, clamped to the image.
double truth_at(const cv::Mat& z, int x, int y) {
  const double v = z.at<float>(std::clamp(y, 0, z.rows - 1), std::clamp(x, 0, z.cols - 1));
  return std::isfinite(v) ? v : 1000.0;
}

void print_diagnostics(const st::ForestResult& r) {
  std::size_t good = 0, bad = 0, bad_edge = 0, bad_far = 0, bad_fg = 0;
  double sq_1_5[2] = {0.0, 0.0};  // [1,5] m squared error of estimates too near / too far
  for (int y = 0; y < r.inv_depth.rows; ++y) {
    for (int x = 0; x < r.inv_depth.cols; ++x) {
      const float d = r.inv_depth.at<float>(y, x);
      if (d != d) continue;
      const double zt = r.true_depth_m.at<float>(y, x), ze = 1.0 / d;
      const double rel = std::isfinite(zt) ? std::abs(ze - zt) / zt : 1e9;
      if (zt >= 1.0 && zt <= 5.0) sq_1_5[ze > zt ? 1 : 0] += (ze - zt) * (ze - zt);
      if (rel <= 0.2) {
        ++good;
        continue;
      }
      ++bad;
      bad_far += ze > zt;
      double z_min = 1e9, z_max = 0.0, fg = 1e9;
      for (int dy = -3; dy <= 3; ++dy) {
        for (int dx = -3; dx <= 3; ++dx) {
          const double v = truth_at(r.true_depth_m, x + dx, y + dy);
          fg = std::min(fg, v);
          if (std::abs(dx) <= 1 && std::abs(dy) <= 1) z_min = std::min(z_min, v), z_max = std::max(z_max, v);
        }
      }
      bad_edge += z_max / z_min > 1.1;
      bad_fg += std::abs(ze - fg) < 0.1 * fg;
    }
  }
  std::printf("diag: good %zu, bad (> 20 %%) %zu: at a depth edge %zu, too far %zu, at the 7x7 foreground depth %zu\n",
              good, bad, bad_edge, bad_far, bad_fg);
  std::printf("diag: [1,5] m sum of squared errors: too near %.0f m^2, too far %.0f m^2\n", sq_1_5[0], sq_1_5[1]);
}

void write_picture(const st::ForestResult& r, const std::string& path) {
  cv::Mat vis;
  cv::cvtColor(r.image, vis, cv::COLOR_GRAY2BGR);
  for (int y = 0; y < vis.rows; ++y) {
    for (int x = 0; x < vis.cols; ++x) {
      const float d = r.inv_depth.at<float>(y, x);
      if (d != d) continue;
      const double zt = r.true_depth_m.at<float>(y, x), ze = 1.0 / d;
      const double rel = std::isfinite(zt) ? std::abs(ze - zt) / zt : 1e9;
      vis.at<cv::Vec3b>(y, x) =
          rel <= 0.2 ? cv::Vec3b(0, 200, 0) : (ze < zt ? cv::Vec3b(0, 0, 255) : cv::Vec3b(255, 0, 0));
    }
  }
  mav::world::write_png(path, vis);  // temporary beside it, then a rename
}

}  // namespace

int main(int argc, char** argv) {
  st::ForestRun run;
  int repeat = 3;
  bool diag = false;
  std::string png;
  CLI::App app{"semi-dense map on a rendered forest flight with true poses"};
  app.add_option("--width", run.width, "image width, px (height = 3/4 width, f = width / 1.6)");
  app.add_option("--duration", run.duration_s, "flight time, s");
  app.add_option("--speed", run.speed_mps, "forward speed, m/s");
  app.add_option("--rate", run.rate_hz, "frame rate, Hz");
  app.add_option("--keyframe-every", run.keyframe_every, "propagate to a new keyframe every k frames (0: never)");
  app.add_option("--noise", run.noise_sigma, "renderer pixel noise, levels");
  app.add_option("--seed", run.forest_seed, "forest seed");
  app.add_option("--preset", run.preset, "forest preset: high or low");
  app.add_option("--buffer", run.options.reference_buffer_frames, "reference buffer frames");
  app.add_option("--min-grad", run.options.min_epipolar_gradient, "min gradient along the epipolar line");
  app.add_option("--own-fraction", run.options.min_own_gradient_fraction, "contour test fraction");
  app.add_option("--retry", run.options.creation_retry_frames, "frames before a failed pixel is tried again");
  app.add_option("--max-search", run.options.max_search_length_px, "max search length, px");
  app.add_option("--repeat", repeat, "runs of the map over the same frames; timings are the fastest");
  app.add_flag("--diag", diag, "print an error breakdown");
  app.add_option("--png", png, "write a picture of good / too near / too far estimates");
  CLI11_PARSE(app, argc, argv);
  run.height = run.width * 3 / 4;
  run.f_px = run.width / 1.6;

  const st::ForestFrames frames = st::render_forest(run);
  st::ForestResult r = st::run_map(run, frames);
  for (int k = 1; k < repeat; ++k) {  // the map is deterministic: only the timings differ
    const st::ForestResult again = st::run_map(run, frames);
    r.observe_ms = std::min(r.observe_ms, again.observe_ms);
    r.regularize_ms = std::min(r.regularize_ms, again.regularize_ms);
    r.propagate_ms = std::min(r.propagate_ms, again.propagate_ms);
  }
  std::printf("%dx%d %s seed %llu, %.1f s at %.1f m/s, %.0f Hz, keyframe every %d, noise %.1f\n", run.width, run.height,
              run.preset.c_str(), static_cast<unsigned long long>(run.forest_seed), run.duration_s, run.speed_mps,
              run.rate_hz, run.keyframe_every, run.noise_sigma);
  std::printf("coverage %.3f  median rel err (<=10 m) %.4f  RMSE [1,5] m %.3f (%zu px)  [5,10] m %.3f (%zu px)\n",
              r.bins.coverage, r.bins.median_rel_10, r.bins.rmse_1_5, r.bins.n_1_5, r.bins.rmse_5_10, r.bins.n_5_10);
  std::printf("per frame (thread CPU, best of %d runs): observe %.2f ms  regularize %.2f ms  (sum %.2f ms)  "
              "propagate %.2f ms per keyframe\n",
              repeat, r.observe_ms, r.regularize_ms, r.observe_ms + r.regularize_ms, r.propagate_ms);
  const auto& s = r.last;
  std::printf("last observe: candidates %zu tried %zu new %zu fused %zu dropped %zu | waiting %zu no-baseline %zu "
              "gradient %zu contour %zu no-ref %zu | out-of-image %zu at-end %zu error %zu ambiguous %zu range %zu "
              "incompatible %zu uncertain %zu | ref age %.2f frames\n",
              s.candidates, s.tried, s.new_hypotheses, s.fused, s.dropped, s.skipped_waiting, s.skipped_no_baseline,
              s.skipped_gradient, s.skipped_contour, s.skipped_no_reference, s.failed_out_of_image,
              s.failed_at_search_end, s.failed_match_error, s.failed_ambiguous, s.failed_out_of_range,
              s.failed_incompatible, s.failed_uncertain, s.mean_reference_age_frames);
  if (diag) print_diagnostics(r);
  if (!png.empty()) write_picture(r, png);
  return 0;
}
