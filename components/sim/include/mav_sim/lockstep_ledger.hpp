#pragma once
// The simulator's book of the lockstep (docs/architecture.md, "Simulated time and lockstep"):
// what each component it waits for has acknowledged, and whether a step is finished. A step is
// finished when every member has finished its tick, every sample written on a counted topic by
// a member (or the simulator) has been taken by every member that reads the topic, and every
// such writer and reader has matched its peers (before the first step: a sample written
// before a reader matched would never arrive, and the simulator would wait for it forever).
// Pure bookkeeping, no DDS: the node feeds it the StepAcks.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace mav::sim {

struct LedgerTopicCount {
  std::string topic;
  std::uint64_t count = 0;    // written / taken so far (cumulative)
  std::uint32_t matched = 0;  // peers matched now
};

/// One component's acknowledgement: its last finished tick and its counts per topic.
struct LedgerEntry {
  std::int64_t tick_ns = -1;  // -1: started, no tick finished yet
  std::vector<LedgerTopicCount> sent;
  std::vector<LedgerTopicCount> received;
};

class LockstepLedger {
 public:
  /// `members`: the instance names the simulator waits for (sim.yaml lockstep_components).
  explicit LockstepLedger(std::vector<std::string> members, std::string coordinator_name = "sim");

  /// Records a member's acknowledgement. Ticks and counts only grow (acks may arrive out of
  /// order over two threads); false for a name that is not a member (ignored).
  bool update(const std::string& component, const LedgerEntry& entry);
  /// The simulator's own endpoints (its truth written, the commands it took); its tick is not used.
  void set_coordinator(const LedgerEntry& entry);

  /// Empty when the step at `tick_ns` is finished (tick_ns < 0: only "every member announced and
  /// matched, nothing in flight"); otherwise what it waits for, for the log and the heartbeat.
  std::string waiting_for(std::int64_t tick_ns) const;

  const std::vector<std::string>& members() const { return members_; }

 private:
  struct Book {
    bool heard = false;
    std::int64_t tick_ns = -1;
    std::map<std::string, LedgerTopicCount> sent, received;
  };
  static void merge(Book& book, const LedgerEntry& entry);

  std::vector<std::string> members_;
  std::string coordinator_name_;
  std::map<std::string, Book> books_;  // members and the coordinator
};

}  // namespace mav::sim
