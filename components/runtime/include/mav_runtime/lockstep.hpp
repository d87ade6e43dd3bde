#pragma once
// Lockstep simulation: the simulator (the coordinator) advances one step only when every listed
// component (a member) has finished its tick and nothing any of them sent is still in flight, so
// a flight is the same on any machine, however slow (docs/architecture.md, "Simulated time and
// lockstep"). The protocol, in the runtime so no node repeats it:
//   * every sample a lockstep participant writes carries the simulated time of the tick that
//     produced it as its DDS source timestamp (the coordinator stamps its truth of step t with
//     t - 1 ns: it belongs before tick t);
//   * a member keeps what it takes and hands it to the callbacks at its next tick, all samples
//     produced before that tick, reader by reader in creation order, each in arrival order;
//   * after the tick it publishes a StepAck with cumulative sent/taken counts per topic.
// A tick thus sees exactly what earlier ticks produced, whatever the order DDS delivered it in.
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace mav::runtime {

class Participant;
class Logger;

enum class LockstepRole {
  kNone,         // realtime: samples go to the callbacks as they arrive
  kMember,       // a component the simulator waits for (deferred delivery, acks)
  kCoordinator,  // the simulator: reliable endpoints and stamped samples, nothing deferred
};

/// One endpoint's count on one topic.
struct LockstepTopicCount {
  std::string topic;
  std::uint64_t count = 0;    // written (sent) / taken, rejected ones included (received)
  std::uint32_t matched = 0;  // remote readers (sent) / writers (received) matched now
};

/// A participant's counted endpoints; topics exempt from counting (the clock, the acks, the
/// heartbeat) are not in it.
struct LockstepCounts {
  std::vector<LockstepTopicCount> sent;
  std::vector<LockstepTopicCount> received;
};

/// Samples written before the tick at `tick_ns` belong to it. A source stamp this large is a
/// wall-clock time from a participant outside the lockstep (a tool): delivered at the next tick.
bool lockstep_sample_due(std::int64_t source_t_ns, std::int64_t tick_ns);

/// The topics of the protocol itself and the heartbeat (wall-clock paced): never counted or
/// deferred (ParticipantOptions::lockstep_exempt_topics).
std::vector<std::string> lockstep_exempt_topics(const std::string& vehicle_id);

/// A member's side of the protocol: follows rt/clock, delivers each tick's samples, runs the
/// component's tick hook and acknowledges. Used by run_component for every component started
/// with --lockstep, and by tests that take part in the lockstep themselves.
class LockstepMember {
 public:
  /// `on_time` sets the member's clock (called first at each tick), `on_tick` runs after the
  /// tick's samples were delivered (a controller's control step), both on the clock's thread.
  LockstepMember(Participant& participant, std::string vehicle_id, std::string component_name,
                 std::function<void(std::int64_t)> on_time, std::function<void(std::int64_t)> on_tick);
  ~LockstepMember();
  LockstepMember(const LockstepMember&) = delete;
  LockstepMember& operator=(const LockstepMember&) = delete;

  /// Starts following the clock and announcing this member (call once its endpoints exist).
  void start();
  /// Stops following the clock: after it returns no tick runs.
  void stop();
  std::int64_t last_tick_ns() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mav::runtime
