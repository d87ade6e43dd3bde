#include "mav_evaluation/pipeline_latency.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace mav::evaluation {
namespace {

constexpr std::int64_t kMs = 1'000'000;

TEST(SimWallMap, WallTimeOfAStampFromTheNewestTruthBeforeIt) {
  SimWallMap map;
  map.add(0, 1000 * kMs);        // sim 0 published at wall 1 s
  map.add(5 * kMs, 1006 * kMs);  // 1 ms late
  EXPECT_EQ(*map.wall_at(0), 1000 * kMs);
  EXPECT_EQ(*map.wall_at(3 * kMs), 1003 * kMs);
  EXPECT_EQ(*map.wall_at(7 * kMs), 1008 * kMs);
  EXPECT_FALSE(map.wall_at(-1));              // before the history
  EXPECT_FALSE(map.wall_at(5 * kMs + 200 * kMs));  // far beyond the newest truth
  map.add(4 * kMs, 0);                        // out of order: ignored
  EXPECT_EQ(*map.wall_at(5 * kMs), 1006 * kMs);
}

TEST(SimWallMap, RealtimeFactorAndBoundedHistory) {
  SimWallMap map(1.0);
  for (int i = 0; i <= 400; ++i) map.add(i * 10 * kMs, i * 20 * kMs);  // half speed over 4 s
  EXPECT_NEAR(map.realtime_factor(), 0.5, 1e-12);
  EXPECT_FALSE(map.wall_at(1000 * kMs));  // older than the 1 s kept
  EXPECT_TRUE(map.wall_at(3500 * kMs));
}

TEST(PipelineLatency, KnownLatenciesPerStageAndStep) {
  PipelineLatency p;
  // 100 frames at 15 Hz; camera +10 ms, vo +30, depth +40, map +50, plan +52, command +60.
  const std::int64_t offsets_ms[kPipelineStages] = {10, 30, 40, 50, 52, 60};
  for (int i = 0; i < 100; ++i) {
    const std::int64_t t = i * 66 * kMs, capture = 5000 * kMs + t;
    p.on_capture(t, capture);
    for (int s = 0; s < kPipelineStages; ++s) p.on_stage(static_cast<PipelineStage>(s), t, capture + offsets_ms[s] * kMs);
    p.on_stage(PipelineStage::kCommand, t, capture + 999 * kMs);  // later commands on the same plan: ignored
  }
  const PipelineFigures f = p.figures(0.0);
  ASSERT_EQ(f.stages.size(), 6u);
  EXPECT_EQ(f.camera_frames, 100u);
  for (int s = 0; s < kPipelineStages; ++s) {
    EXPECT_EQ(f.stages[s].frames, 100u);
    EXPECT_NEAR(f.stages[s].p50_ms, offsets_ms[s], 1e-9) << f.stages[s].name;
    EXPECT_NEAR(f.stages[s].p95_ms, offsets_ms[s], 1e-9);
    EXPECT_NEAR(f.stages[s].reached_fraction, 1.0, 1e-12);
  }
  EXPECT_NEAR(f.stages[1].step_p50_ms, 20.0, 1e-9);  // camera -> vo
  EXPECT_NEAR(f.stages[5].step_p50_ms, 8.0, 1e-9);   // plan -> command
  EXPECT_EQ(f.stages[0].name, "camera");
  EXPECT_EQ(f.stages[5].name, "command");
  EXPECT_NEAR(f.vo_dropped_fraction, 0.0, 1e-12);
  EXPECT_NEAR(f.stages[0].rate_hz, 100.0 / (99 * 0.066), 1e-9);  // frames over the span
}

TEST(PipelineLatency, DroppedFramesAndTheSettlingMargin) {
  PipelineLatency p;
  // 30 frames over 2.9 s; the VO skips every 10th; the last 10 (the last second) never reach the
  // VO because the flight stopped: they are not counted as drops.
  for (int i = 0; i < 30; ++i) {
    const std::int64_t t = i * 100 * kMs;
    p.on_capture(t, t);
    p.on_stage(PipelineStage::kCamera, t, t + kMs);
    if (i < 20 && i % 10 != 3) p.on_stage(PipelineStage::kVo, t, t + 20 * kMs);
  }
  const PipelineFigures f = p.figures(1.0);
  // Settled: captures <= 2.9 - 1.0 = 1.9 s: frames 0..19, of which 2 were skipped.
  EXPECT_NEAR(f.vo_dropped_fraction, 2.0 / 20.0, 1e-12);
  EXPECT_EQ(f.stages[1].frames, 18u);
  EXPECT_TRUE(std::isnan(f.stages[2].p50_ms));  // no depth maps at all
  EXPECT_EQ(f.stages[2].frames, 0u);
}

TEST(PipelineLatency, StepFromTheNearestStageReachedAndOutputsWithoutCapture) {
  PipelineLatency p;
  p.on_capture(0, 0);
  p.on_stage(PipelineStage::kVo, 0, 30 * kMs);
  p.on_stage(PipelineStage::kMap, 0, 70 * kMs);  // no depth stage for this frame
  p.on_stage(PipelineStage::kMap, 5 * kMs, 1);   // a frame whose capture was never seen: left out
  const PipelineFigures f = p.figures(0.0);
  EXPECT_EQ(f.camera_frames, 1u);
  EXPECT_NEAR(f.stages[3].step_p50_ms, 40.0, 1e-9);  // map - vo
  EXPECT_EQ(f.stages[3].frames, 1u);
}

}  // namespace
}  // namespace mav::evaluation
