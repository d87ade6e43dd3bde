// The map on rendered forest frames with ground-truth poses: 1.5 m/s forward in the dense forest
// at 15 Hz (seed Sec. VI). An upper bound for the full VO, whose tracking
// adds pose error; the targets for the full VO at 640 x 480 are RMSE <= 0.3 m in
// [1, 5] m, <= 1.0 m in [5, 10] m, coverage >= 10 %, median relative error <= 5 % within 10 m.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>

#include "forest_sequence.hpp"

namespace st = mav::semidense::testing;

namespace {
void print(const char* name, const st::ForestResult& r) {
  std::printf("  %s: coverage %.3f, median rel (<=10 m) %.4f, RMSE [1,5] %.3f m (%zu px), [5,10] %.3f m (%zu px)\n",
              name, r.bins.coverage, r.bins.median_rel_10, r.bins.rmse_1_5, r.bins.n_1_5, r.bins.rmse_5_10,
              r.bins.n_5_10);
}
}  // namespace

TEST(Forest, KeyframeEveryFiveFrames640TruePoses) {
  // The setting: 640 x 480, 1.5 m/s, 15 Hz, dense forest; a new keyframe every 5 frames
  // (0.5 m), the map evaluated after 2 s.
  st::ForestRun run;
  run.width = 640, run.height = 480, run.f_px = 400.0;
  run.duration_s = 2.0;
  run.keyframe_every = 5;
  const st::ForestResult r = st::run_forest(run);
  print("640x480, keyframe every 5 frames", r);
  EXPECT_GT(r.bins.coverage, 0.10);
  EXPECT_LT(r.bins.median_rel_10, 0.05);
  EXPECT_LT(r.bins.rmse_1_5, 0.3);
  EXPECT_LT(r.bins.rmse_5_10, 1.0);
  EXPECT_GT(r.bins.n_1_5, 10000u);  // the bins are well populated
  EXPECT_GT(r.bins.n_5_10, 5000u);
}

TEST(Forest, HeldKeyframe320TruePoses) {
  // Half resolution, keyframe held for 1.5 s (2.25 m): the baseline keeps growing. Disparities
  // are half those at 640 x 480, so the depth bins get wider bounds than the targets.
  st::ForestRun run;
  run.duration_s = 1.5;
  const st::ForestResult r = st::run_forest(run);
  print("320x240, keyframe held", r);
  EXPECT_GT(r.bins.coverage, 0.10);
  EXPECT_LT(r.bins.median_rel_10, 0.03);
  EXPECT_LT(r.bins.rmse_1_5, 0.5);
  EXPECT_LT(r.bins.rmse_5_10, 1.0);
}

TEST(Forest, CandidateRangesOnThePoolGiveTheMapOfOnePass) {
  // Without a creation budget observe() splits the candidates into ranges run on OpenCV's pool
  // (and regularize() its rows into bands); a budget too large to run out forces one range in
  // order. The maps must agree bit for bit: each candidate touches only its own pixel.
  st::ForestRun run;
  run.width = 640, run.height = 480, run.f_px = 400.0;
  run.duration_s = 1.0;
  run.keyframe_every = 5;
  const st::ForestFrames frames = st::render_forest(run);
  st::ForestRun one_pass = run;
  one_pass.options.max_creation_searches_per_frame = 100000000;
  const st::ForestResult pooled = st::run_map(run, frames);
  const st::ForestResult serial = st::run_map(one_pass, frames);
  const auto same_bits = [](const cv::Mat& a, const cv::Mat& b) {
    return a.size() == b.size() && a.type() == b.type() && std::memcmp(a.data, b.data, a.total() * a.elemSize()) == 0;
  };
  EXPECT_TRUE(same_bits(pooled.inv_depth, serial.inv_depth));
  EXPECT_TRUE(same_bits(pooled.inv_depth_var, serial.inv_depth_var));
  EXPECT_TRUE(same_bits(pooled.validity, serial.validity));
  EXPECT_EQ(pooled.last.tried, serial.last.tried);
  EXPECT_EQ(pooled.last.fused, serial.last.fused);
  EXPECT_EQ(pooled.last.new_hypotheses, serial.last.new_hypotheses);
  EXPECT_EQ(pooled.last.dropped, serial.last.dropped);
  EXPECT_EQ(pooled.last.valid_after, serial.last.valid_after);
  EXPECT_EQ(pooled.last.max_reference_age_frames, serial.last.max_reference_age_frames);
  EXPECT_GT(pooled.last.valid_after, 10000u);  // a real map, not two empty ones
}
