#include "mav_evaluation/fault_outcome.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>

namespace mav::evaluation {

namespace {

double seconds(std::int64_t ns) { return 1e-9 * static_cast<double>(ns); }

}  // namespace

FaultOutcome evaluate_fault(const FaultTimeline& tl, const FaultSpec& spec, const std::vector<std::string>& processes,
                            std::int64_t injected_t_ns, std::int64_t ended_t_ns, const FaultEvaluationOptions& o) {
  FaultOutcome out;
  out.spec = spec;
  out.processes = processes;
  out.injected_t_ns = injected_t_ns;
  out.ended_t_ns = ended_t_ns;
  const std::int64_t give_up_ns = ended_t_ns + static_cast<std::int64_t>(o.give_up_s * 1e9);

  // Rejoin: per process, its first sign of life after the fault ended, the latest of them.
  bool all_back = !processes.empty();
  std::int64_t rejoined_ns = ended_t_ns;
  for (const std::string& p : processes) {
    std::uint64_t uptime_before = 0;
    bool have_before = false;
    for (const auto& b : tl.beats) {
      if (b.component == p && b.t_ns <= injected_t_ns) uptime_before = b.uptime_ms, have_before = true;
    }
    std::optional<std::int64_t> back;
    for (const auto& b : tl.beats) {
      if (b.component != p || b.t_ns <= ended_t_ns || b.t_ns > give_up_ns) continue;
      // A killed process is back when a new instance beats (its uptime starts again); a stalled
      // one when it beats at all after SIGCONT.
      const bool new_instance = !have_before || b.uptime_ms < uptime_before;
      if (spec.action == FaultAction::kStall || new_instance) {
        back = b.t_ns;
        break;
      }
    }
    if (!back) {
      all_back = false;
      break;
    }
    rejoined_ns = std::max(rejoined_ns, *back);
  }
  if (all_back) out.rejoin_s = seconds(rejoined_ns - ended_t_ns);

  // Resume: the first command flying a trajectory planned on a frame taken after the fault ended.
  std::int64_t resumed_ns = give_up_ns;
  for (const auto& c : tl.commands) {
    if (c.t_ns > ended_t_ns && c.t_ns <= give_up_ns && c.trajectory_perception_t_ns > ended_t_ns) {
      out.resume_s = seconds(c.t_ns - ended_t_ns);
      resumed_ns = c.t_ns;
      break;
    }
  }

  const std::int64_t window_end_ns =
      std::isnan(out.resume_s) ? give_up_ns : resumed_ns + static_cast<std::int64_t>(o.margin_s * 1e9);
  out.window_s = seconds(window_end_ns - injected_t_ns);
  const std::int64_t braked_ns = injected_t_ns + static_cast<std::int64_t>(o.brake_delay_s * 1e9);
  // Resumed before the failsafe could have braked: there was no time "down" to measure.
  if (resumed_ns < braked_ns) out.max_speed_while_down_mps = std::numeric_limits<double>::quiet_NaN();
  for (const auto& t : tl.truth) {
    if (t.t_ns <= injected_t_ns) out.speed_at_fault_mps = t.speed_mps;
    if (t.t_ns >= braked_ns && t.t_ns < resumed_ns) {
      out.max_speed_while_down_mps = std::max(out.max_speed_while_down_mps, t.speed_mps);
    }
  }
  const auto in_window = [&](std::int64_t t) { return t >= injected_t_ns && t <= window_end_ns; };
  out.contacts = static_cast<std::size_t>(std::count_if(tl.contact_t_ns.begin(), tl.contact_t_ns.end(), in_window));
  out.interventions =
      static_cast<std::size_t>(std::count_if(tl.intervention_t_ns.begin(), tl.intervention_t_ns.end(), in_window));
  return out;
}

}  // namespace mav::evaluation
