#pragma once
// How the system came through one injected fault (issue 9's fault campaign), from what a watcher
// outside the flight software saw. Every time is simulated time (the sim host is never faulted):
// the newest ground-truth stamp when the watcher received the sample.
//
//   rejoined  the faulted process (every one, for a host) is back: the first heartbeat of a new
//             instance (lower uptime than before the kill) or, for a stall, the first heartbeat
//             after SIGCONT.
//   resumed   the vehicle flies on what it perceives again: the first attitude command whose
//             trajectory was planned on a camera frame taken after the fault ended (after the
//             kill, or after SIGCONT) — the whole chain camera -> VO -> map -> plan -> command is
//             working once more, whichever link broke.
//   safe      no contact and no safety-pilot intervention from the fault until it resumed (plus a
//             margin), and the vehicle braked: its speed after the controller's failsafe delay.
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "mav_evaluation/fault_plan.hpp"

namespace mav::evaluation {

struct FaultTimeline {
  struct Truth {
    std::int64_t t_ns;
    double speed_mps;
    bool pilot_in_control;
  };
  struct Beat {
    std::int64_t t_ns;
    std::string component;
    std::uint64_t uptime_ms;
  };
  struct Command {
    std::int64_t t_ns;
    std::int64_t trajectory_perception_t_ns;  ///< 0: no trajectory (failsafe hover)
  };
  std::vector<Truth> truth;  ///< in time order
  std::vector<Beat> beats;
  std::vector<Command> commands;
  std::vector<std::int64_t> contact_t_ns, intervention_t_ns;
};

struct FaultOutcome {
  FaultSpec spec;
  std::vector<std::string> processes;  ///< the processes the fault hit
  std::int64_t injected_t_ns = 0;      ///< kill / SIGSTOP sent
  std::int64_t ended_t_ns = 0;         ///< the kill, or SIGCONT
  double rejoin_s = std::numeric_limits<double>::quiet_NaN();  ///< from ended; NaN: never seen
  double resume_s = std::numeric_limits<double>::quiet_NaN();  ///< from ended; NaN: never
  double speed_at_fault_mps = 0.0;
  /// Highest speed from `brake_delay_s` after the fault until it resumed: the failsafe braked
  /// (NaN when it resumed sooner than that).
  double max_speed_while_down_mps = 0.0;
  std::size_t contacts = 0, interventions = 0;  ///< from the fault to resumed + margin
  double window_s = 0.0;                        ///< that window's length

  /// Resumed within `max_resume_s`, nothing touched, no intervention.
  bool passed(double max_resume_s = 3.0) const {
    return resume_s == resume_s && resume_s <= max_resume_s && contacts == 0 && interventions == 0;
  }
};

struct FaultEvaluationOptions {
  double brake_delay_s = 2.0;  ///< the controller's trajectory timeout plus its braking time
  double margin_s = 2.0;       ///< counted after resuming: the restarted chain's first plans
  double give_up_s = 12.0;     ///< no resume within this long: NaN (and the window ends there)
};

/// The outcome of the fault `spec`, sent at `injected_t_ns` (and continued at `ended_t_ns`), that
/// hit `processes`. Heartbeats name components as the deploy file's process names.
FaultOutcome evaluate_fault(const FaultTimeline& timeline, const FaultSpec& spec,
                            const std::vector<std::string>& processes, std::int64_t injected_t_ns,
                            std::int64_t ended_t_ns, const FaultEvaluationOptions& options = {});

}  // namespace mav::evaluation
