#pragma once
// Faults injected into a flying system (issue 9's fault campaign): which process is killed or
// stalled, and when. A spec reads "<action>:<target>@<t_s>":
//   kill:planner@30              SIGKILL to the planner 30 s of simulated time into the flight
//   stall:direct_vo@45           SIGSTOP to the direct VO, SIGCONT 2 s later
//   stall=3.5:mapper@45          the same with a 3.5 s stall
//   kill:host=base_station@60    SIGKILL to every process of the base-station host at once
// The launcher's restart policy (deploy file) then does what it does after a crash.
#include <string>
#include <string_view>
#include <vector>

namespace mav::evaluation {

enum class FaultAction { kKill, kStall };

struct FaultSpec {
  FaultAction action = FaultAction::kKill;
  std::string target;      ///< a process name of the deploy file, or a host name when is_host
  bool is_host = false;    ///< every process of host `target`
  double at_s = 0.0;       ///< simulated seconds after the flight's first ground truth
  double stall_s = 2.0;    ///< SIGSTOP to SIGCONT, for kStall

  /// "kill planner", "stall direct_vo 2 s", "kill host base_station".
  std::string label() const;
  /// The spec's text form (parse_fault(to_string()) gives it back).
  std::string to_string() const;
};

/// Parses one spec; throws std::invalid_argument naming the text, the part that is wrong and
/// what is allowed (actions kill|stall[=S] with S in [0.1, 60] s, t_s in [0, 1e5]).
FaultSpec parse_fault(std::string_view text);

/// The campaign's default schedule: a kill of every process in `components` in turn, then a
/// 2 s stall of `stall_target`, then a kill of every process of host `host_target`; the first
/// at `first_at_s`, one every `spacing_s`.
std::vector<FaultSpec> fault_campaign_schedule(const std::vector<std::string>& components,
                                               const std::string& stall_target, const std::string& host_target,
                                               double first_at_s, double spacing_s);

}  // namespace mav::evaluation
