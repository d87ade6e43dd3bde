#pragma once
// Latency and delivery of every camera frame through the perception-to-command chain of a flight
// (seed Sec. VI: camera -> direct VO -> depth map -> map -> receding-horizon plan -> attitude
// command), measured from outside the flight software on one machine's wall clock.
//
// A frame is named by its camera stamp (simulation time t of the image). Each stage's output
// carries that stamp (VoPose / DepthMap / ObstacleMap header, Trajectory.perception_t_ns,
// AttitudeCommand.trajectory_perception_t_ns); its DDS source timestamp says when the stage was
// done with it. The frame's capture is when the simulated world was at t: the simulator's
// ground truth at t is published then, so the wall time of a stamp comes from the newest truth
// sample at or before it (SimWallMap). Latencies are therefore "world at t -> output published",
// rendering and JPEG encoding included, as a real camera's exposure-to-command latency would be.
#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace mav::evaluation {

/// Simulation time -> wall time, from (sim t, wall publish time) pairs of the simulator's truth.
class SimWallMap {
 public:
  /// Keeps pairs covering the last `history_s` of simulation time; older ones are dropped.
  explicit SimWallMap(double history_s = 10.0) : history_ns_(static_cast<std::int64_t>(history_s * 1e9)) {}
  /// Pairs out of simulation-time order are ignored (a reordered sample adds nothing).
  void add(std::int64_t sim_t_ns, std::int64_t wall_ns);
  /// Wall time when the world was at `sim_t_ns`: the newest pair at or before it plus the
  /// simulation time since (the simulator is paced 1:1 between two truth samples). None when the
  /// stamp is older than the history or newer than the newest pair by more than `max_ahead_s`.
  std::optional<std::int64_t> wall_at(std::int64_t sim_t_ns, double max_ahead_s = 0.1) const;
  /// Simulated seconds per wall second between the first and the newest pair (0 when < 2 pairs).
  double realtime_factor() const;

 private:
  std::int64_t history_ns_;
  std::deque<std::pair<std::int64_t, std::int64_t>> pairs_;  // (sim, wall), increasing sim
  std::optional<std::pair<std::int64_t, std::int64_t>> first_;
};

enum class PipelineStage { kCamera = 0, kVo, kDepth, kMap, kPlan, kCommand };
constexpr int kPipelineStages = 6;
/// "camera", "vo", "depth", "map", "plan", "command".
const char* to_string(PipelineStage stage);

struct StageFigures {
  std::string name;
  std::size_t frames = 0;         ///< frames that reached this stage
  double reached_fraction = 0.0;  ///< of the camera frames captured before the settling margin
  double rate_hz = 0.0;           ///< frames reaching it per wall second of the camera frames' span
  /// From capture to this stage's output, ms (NaN without samples).
  double p50_ms = 0.0, p95_ms = 0.0, p99_ms = 0.0, max_ms = 0.0;
  /// From the previous stage the frame reached to this one, ms.
  double step_p50_ms = 0.0, step_p95_ms = 0.0;
};

struct PipelineFigures {
  std::vector<StageFigures> stages;  ///< in chain order
  std::size_t camera_frames = 0;     ///< with a known capture time
  /// Camera frames the direct VO never tracked (of those captured before the margin), the
  /// real-time pipeline's frame drops.
  double vo_dropped_fraction = 0.0;
  double wall_span_s = 0.0;
};

/// Collects the stage outputs of one flight. Not thread-safe: the caller locks.
class PipelineLatency {
 public:
  /// The capture time of frame `frame_t_ns`; a frame without one is not counted.
  void on_capture(std::int64_t frame_t_ns, std::int64_t capture_wall_ns);
  /// Stage `stage` finished frame `frame_t_ns` at wall `wall_ns`; only the first time counts (a
  /// depth map refined by the same frame twice, the controller's many commands on one plan).
  void on_stage(PipelineStage stage, std::int64_t frame_t_ns, std::int64_t wall_ns);
  /// Frames captured in the last `settle_s` of the flight are left out of the reached fractions
  /// (their outputs may still have been on the way when it stopped).
  PipelineFigures figures(double settle_s = 1.0) const;
  std::size_t frames() const { return frames_.size(); }

 private:
  static constexpr std::int64_t kUnset = INT64_MIN;
  struct Frame {
    std::int64_t stage_wall_ns[kPipelineStages] = {kUnset, kUnset, kUnset, kUnset, kUnset, kUnset};
    std::int64_t capture_wall_ns = kUnset;
  };
  static constexpr std::size_t kMaxFrames = 2'000'000;  // > 36 h at 15 Hz: bounded memory
  std::map<std::int64_t, Frame> frames_;
};

}  // namespace mav::evaluation
