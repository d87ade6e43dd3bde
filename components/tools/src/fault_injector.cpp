#include "fault_injector.hpp"

#include <signal.h>

#include <chrono>
#include <cmath>
#include <stdexcept>

#include "mav_launch/supervisor.hpp"

namespace mav::tools {

FaultInjector::FaultInjector(std::vector<evaluation::FaultSpec> faults, const std::vector<launch::ProcessSpec>& processes) {
  std::string names, hosts;
  for (const auto& p : processes) {
    names += (names.empty() ? "" : "|") + p.name;
    if (hosts.find(p.host) == std::string::npos) hosts += (hosts.empty() ? "" : "|") + p.host;
  }
  for (evaluation::FaultSpec& f : faults) {
    Scheduled s;
    for (const auto& p : processes) {
      if ((f.is_host ? p.host : p.name) == f.target) s.processes.push_back(p.name);
    }
    if (s.processes.empty()) {
      throw std::invalid_argument("fault '" + f.to_string() + "': " + (f.is_host ? "host '" : "process '") + f.target +
                                  "' is not in this flight (" + (f.is_host ? "hosts: " + hosts : "processes: " + names) +
                                  ")");
    }
    for (const std::string& p : s.processes) {
      if (p == "sim") {
        throw std::invalid_argument("fault '" + f.to_string() +
                                    "': the simulator is the world and the airframe, not flight software; it is "
                                    "never faulted");
      }
    }
    s.spec = std::move(f);
    faults_.push_back(std::move(s));
  }
}

namespace {

std::int64_t wall_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

}  // namespace

void FaultInjector::poll(double sim_s, std::int64_t now_ns, launch::Supervisor& supervisor) {
  for (Scheduled& s : faults_) {
    const bool stall = s.spec.action == evaluation::FaultAction::kStall;
    if (!s.sent && sim_s >= s.spec.at_s) {
      for (const std::string& p : s.processes) supervisor.inject_signal(p, stall ? SIGSTOP : SIGKILL);
      s.sent = true;
      s.sent_t_ns = now_ns;
      s.sent_wall_ns = wall_ns();
      if (!stall) {
        s.ended = true;
        s.ended_t_ns = now_ns;
        s.ended_wall_ns = s.sent_wall_ns;
        s.ended_sim_s = sim_s;
      }
    }
    if (s.sent && !s.ended && sim_s >= s.spec.at_s + s.spec.stall_s) {
      for (const std::string& p : s.processes) supervisor.inject_signal(p, SIGCONT);
      s.ended = true;
      s.ended_t_ns = now_ns;
      s.ended_wall_ns = wall_ns();
      s.ended_sim_s = sim_s;
    }
  }
}

bool FaultInjector::finished(double sim_s, double settle_s) const {
  double last = 0.0;
  for (const Scheduled& s : faults_) {
    if (!s.ended) return false;
    last = std::max(last, s.ended_sim_s);
  }
  return sim_s >= last + settle_s;
}

std::vector<evaluation::FaultOutcome> FaultInjector::outcomes(const evaluation::FaultTimeline& timeline) const {
  std::vector<evaluation::FaultOutcome> out;
  for (const Scheduled& s : faults_) {
    if (!s.sent) continue;
    // A stall still on when the flight ended: measured from the end of the flight (never resumed).
    const std::int64_t ended = s.ended ? s.ended_t_ns : s.sent_t_ns + static_cast<std::int64_t>(s.spec.stall_s * 1e9);
    out.push_back(evaluation::evaluate_fault(timeline, s.spec, s.processes, s.sent_t_ns, ended));
  }
  return out;
}

nlohmann::ordered_json faults_json(const std::vector<evaluation::FaultOutcome>& outcomes, double max_resume_s) {
  const auto num = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
  nlohmann::ordered_json out = nlohmann::json::array();
  for (const evaluation::FaultOutcome& o : outcomes) {
    out.push_back({{"fault", o.spec.label()},
                   {"spec", o.spec.to_string()},
                   {"processes", o.processes},
                   {"t_s", 1e-9 * static_cast<double>(o.injected_t_ns)},
                   {"rejoin_s", num(o.rejoin_s)},
                   {"resume_s", num(o.resume_s)},
                   {"speed_at_fault_mps", o.speed_at_fault_mps},
                   {"max_speed_while_down_mps", num(o.max_speed_while_down_mps)},
                   {"contacts", o.contacts},
                   {"interventions", o.interventions},
                   {"window_s", o.window_s},
                   {"passed", o.passed(max_resume_s)}});
  }
  return out;
}

}  // namespace mav::tools
