#pragma once
// What the `mav fly --mission` harness sees of a flight, from outside the flight software: the
// simulator's truth, contacts and the safety pilot's interventions (the paper's figure), every
// component's heartbeat (CPU, memory), and each camera frame's way through the pipeline (video
// -> VO pose -> depth map -> obstacle map -> trajectory -> attitude command) for the per-stage
// latencies, plus the example frames of the report. Subscribes on construction; thread-safe.
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "flight_frames.hpp"
#include "mav_evaluation/pipeline_latency.hpp"
#include "mav_runtime/participant.hpp"

namespace mav::tools {

struct ComponentHealth {
  std::string state;
  float cpu_percent = 0.0f;  ///< of the last heartbeat
  double cpu_sum = 0.0, cpu_max = 0.0;
  std::size_t beats = 0;
  std::uint64_t peak_rss_bytes = 0;
  std::string detail;
  std::map<std::string, std::uint64_t> counters;  ///< of the last heartbeat (drops, rejections, ...)
};

struct FlightIntervention {
  std::int64_t t_ns;
  Eigen::Vector2d xy;
  double speed_mps;
  std::string reason;
  double autonomous_since_previous_m;
};

struct FlightContact {
  std::int64_t t_ns;
  Eigen::Vector2d xy;
  double speed_mps;
  double at_distance_m;
};

/// How far the state estimate (the frame the controller and planner fly in) is from the truth:
/// position with the take-off offset removed (the estimate's origin is the take-off point),
/// heading; sampled once a second of simulation time.
struct EstimateDrift {
  std::vector<double> t_s, position_error_m, yaw_error_rad;
};

/// A consistent copy of the flight's figures so far.
struct FlightProgress {
  double distance_m = 0.0, autonomous_m = 0.0, sim_s = 0.0;
  /// Of autonomous_m, what was flown while the controller flew no plan (no command yet, or its
  /// failsafe hover: trajectory_perception_t_ns 0) — wind drift, not the flight software flying.
  double without_plan_m = 0.0;
  std::size_t interventions = 0, contacts = 0;
  bool have_truth = false;
};

class FlightWatch {
 public:
  /// Subscribes to vehicle `vehicle`'s topics on `participant` (which must outlive this).
  /// `components`: the processes of the flight; a heartbeat of any other name is refused (a
  /// faulty or hostile peer's). Empty: any name.
  FlightWatch(runtime::Participant& participant, const std::string& vehicle, FlightFramesOptions frames = {},
              std::vector<std::string> components = {});
  ~FlightWatch();
  FlightWatch(const FlightWatch&) = delete;
  FlightWatch& operator=(const FlightWatch&) = delete;

  FlightProgress progress() const;

  /// The summary sections: distances, events, components, pipeline, frames (PNG files written
  /// into `out_dir`/frames). Stops listening first.
  struct Result {
    FlightProgress progress;
    Eigen::Vector2d first_xy = Eigen::Vector2d::Zero(), last_xy = Eigen::Vector2d::Zero();
    std::vector<Eigen::Vector2d> path;  ///< every 0.25 m
    /// The true pose every 0.1 s of simulated time: (t s, x, y, z m, yaw rad, pilot in control).
    struct PathSample {
      double t_s, x_m, y_m, z_m, yaw_rad;
      bool pilot;
    };
    std::vector<PathSample> truth_10hz;
    std::vector<FlightIntervention> interventions;
    std::vector<FlightContact> contacts;
    std::map<std::string, ComponentHealth> health;
    evaluation::PipelineFigures pipeline;
    double realtime_factor = 0.0;
    std::vector<FlightFrame> frames;
    EstimateDrift drift;
    /// Samples the watch refused: another vehicle's, non-finite, out of order or beyond the
    /// simulator's clock, heartbeats of no process of the flight (mav fly --garbage sends them).
    std::uint64_t rejected_samples = 0;
  };
  Result finish();

 private:
  struct State;
  struct Subscriptions;
  std::unique_ptr<State> state_;
  std::unique_ptr<Subscriptions> subs_;
};

}  // namespace mav::tools
