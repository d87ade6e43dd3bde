#pragma once
// Sends a flight's scheduled faults (mav_evaluation/fault_plan.hpp) through the launcher's
// supervisor at their simulated times, and turns what the FaultWatch saw into outcomes.
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "mav_evaluation/fault_outcome.hpp"
#include "mav_launch/process_spec.hpp"

namespace mav::launch {
class Supervisor;
}

namespace mav::tools {

class FaultInjector {
 public:
  /// Throws std::invalid_argument for a target that is no process (or host) of `processes`,
  /// naming the ones there are, and for a target that is the simulator (it stands for the
  /// world and the airframe, not for flight software).
  FaultInjector(std::vector<evaluation::FaultSpec> faults, const std::vector<launch::ProcessSpec>& processes);

  /// Sends what is due at `sim_s` (simulated seconds since the first truth; `now_ns` its stamp).
  void poll(double sim_s, std::int64_t now_ns, launch::Supervisor& supervisor);
  /// Every fault sent and continued, and `settle_s` of simulated time passed since the last.
  bool finished(double sim_s, double settle_s) const;
  bool empty() const { return faults_.empty(); }

  /// One outcome per fault that was sent (in schedule order).
  std::vector<evaluation::FaultOutcome> outcomes(const evaluation::FaultTimeline& timeline) const;

  struct Scheduled {
    evaluation::FaultSpec spec;
    std::vector<std::string> processes;
    bool sent = false, ended = false;
    std::int64_t sent_t_ns = 0, ended_t_ns = 0;            ///< simulated time
    std::int64_t sent_wall_ns = 0, ended_wall_ns = 0;      ///< system clock (a recording's log times)
    double ended_sim_s = 0.0;
  };
  const std::vector<Scheduled>& schedule() const { return faults_; }

 private:
  std::vector<Scheduled> faults_;
};

/// The outcomes as summary.json's "faults" array.
nlohmann::ordered_json faults_json(const std::vector<evaluation::FaultOutcome>& outcomes, double max_resume_s);

}  // namespace mav::tools
