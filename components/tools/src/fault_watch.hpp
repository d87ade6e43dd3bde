#pragma once
// What the fault campaign needs to see of a flight (mav_evaluation/fault_outcome.hpp): the true
// speed, heartbeats with their uptime, the attitude commands with the frame their trajectory was
// planned on, contacts and interventions — each stamped with the simulated time the watcher knew
// when it arrived (the newest ground truth), so that a faulted component's own clock never enters.
#include <cstdint>
#include <memory>
#include <string>

#include "mav_evaluation/fault_outcome.hpp"
#include "mav_runtime/participant.hpp"

namespace mav::tools {

class FaultWatch {
 public:
  FaultWatch(runtime::Participant& participant, const std::string& vehicle);
  ~FaultWatch();
  FaultWatch(const FaultWatch&) = delete;
  FaultWatch& operator=(const FaultWatch&) = delete;

  /// The newest ground-truth stamp, -1 before the first.
  std::int64_t sim_now_ns() const;
  /// A copy of what was seen so far.
  evaluation::FaultTimeline timeline() const;

 private:
  struct State;
  struct Subscriptions;
  std::unique_ptr<State> state_;
  std::unique_ptr<Subscriptions> subs_;
};

}  // namespace mav::tools
