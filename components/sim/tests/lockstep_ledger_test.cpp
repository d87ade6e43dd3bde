// The lockstep ledger: a step is finished only when every member finished its tick, every
// sample written is taken by every member reading it, and every endpoint matched its peers.
#include <gtest/gtest.h>

#include "mav_sim/lockstep_ledger.hpp"

using mav::sim::LedgerEntry;
using mav::sim::LockstepLedger;

namespace {

LedgerEntry entry(std::int64_t tick, std::vector<mav::sim::LedgerTopicCount> sent,
                  std::vector<mav::sim::LedgerTopicCount> received) {
  LedgerEntry e;
  e.tick_ns = tick;
  e.sent = std::move(sent);
  e.received = std::move(received);
  return e;
}

}  // namespace

TEST(LockstepLedger, WaitsUntilEveryMemberAnnouncedItself) {
  LockstepLedger ledger({"sensors", "controller"});
  EXPECT_EQ(ledger.waiting_for(-1), "no acknowledgement yet from sensors, controller");
  ledger.update("sensors", entry(-1, {}, {}));
  EXPECT_EQ(ledger.waiting_for(-1), "no acknowledgement yet from controller");
  ledger.update("controller", entry(-1, {}, {}));
  EXPECT_EQ(ledger.waiting_for(-1), "");
  EXPECT_FALSE(ledger.update("monitor", entry(5, {}, {})));  // not a member: ignored
}

TEST(LockstepLedger, StepFinishedOnlyWhenEveryMemberFinishedItsTick) {
  LockstepLedger ledger({"a", "b"});
  constexpr std::int64_t kTick = 10'000'000, kEarlier = 5'000'000;
  ledger.update("a", entry(kTick, {}, {}));
  ledger.update("b", entry(kEarlier, {}, {}));
  EXPECT_EQ(ledger.waiting_for(kTick), "b to finish t = 0.010 s");
  ledger.update("b", entry(kTick, {}, {}));
  EXPECT_EQ(ledger.waiting_for(kTick), "");
  // An older ack arriving late changes nothing.
  ledger.update("b", entry(kEarlier, {}, {}));
  EXPECT_EQ(ledger.waiting_for(kTick), "");
}

TEST(LockstepLedger, WaitsForEverySampleToBeTakenByEveryReader) {
  LockstepLedger ledger({"sensors", "estimator", "vo"});
  ledger.set_coordinator(entry(-1, {{"truth", 3, 1}}, {{"cmd", 0, 1}}));
  ledger.update("sensors", entry(0, {{"imu", 4, 2}}, {{"truth", 3, 1}}));
  ledger.update("estimator", entry(0, {{"cmd", 0, 1}}, {{"imu", 4, 1}}));
  ledger.update("vo", entry(0, {}, {{"imu", 3, 1}}));
  EXPECT_EQ(ledger.waiting_for(0), "vo to take 1 sample(s) on imu");
  ledger.update("vo", entry(0, {}, {{"imu", 4, 1}}));
  EXPECT_EQ(ledger.waiting_for(0), "");
  // The coordinator's own writes count: one more truth sample not yet taken by the sensors.
  ledger.set_coordinator(entry(-1, {{"truth", 4, 1}}, {{"cmd", 0, 1}}));
  EXPECT_EQ(ledger.waiting_for(-1), "sensors to take 1 sample(s) on truth");
  // The coordinator reads the commands: the estimator here wrote one it has not taken yet.
  ledger.update("sensors", entry(0, {{"imu", 4, 2}}, {{"truth", 4, 1}}));
  ledger.update("estimator", entry(0, {{"cmd", 1, 1}}, {{"imu", 4, 1}}));
  EXPECT_EQ(ledger.waiting_for(0), "sim to take 1 sample(s) on cmd");
  ledger.set_coordinator(entry(-1, {{"truth", 4, 1}}, {{"cmd", 1, 1}}));
  EXPECT_EQ(ledger.waiting_for(0), "");
}

TEST(LockstepLedger, MoreTakenThanWrittenIsAToolOutsideTheLockstep) {
  LockstepLedger ledger({"planner", "controller"});
  ledger.update("planner", entry(0, {{"trajectory", 2, 1}}, {}));
  ledger.update("controller", entry(0, {}, {{"trajectory", 5, 2}}));
  EXPECT_EQ(ledger.waiting_for(0), "");
}

TEST(LockstepLedger, WaitsUntilWritersAndReadersMatchedTheirPeers) {
  LockstepLedger ledger({"sensors", "estimator", "vo"});
  ledger.update("sensors", entry(-1, {{"imu", 0, 1}}, {}));
  ledger.update("estimator", entry(-1, {}, {{"imu", 0, 1}}));
  ledger.update("vo", entry(-1, {}, {{"imu", 0, 0}}));
  EXPECT_EQ(ledger.waiting_for(-1), "sensors's writer on imu matched 1 of 2 readers");
  ledger.update("sensors", entry(-1, {{"imu", 0, 2}}, {}));
  EXPECT_EQ(ledger.waiting_for(-1), "vo's reader on imu matched 0 of 1 writers");
  ledger.update("vo", entry(-1, {}, {{"imu", 0, 1}}));
  EXPECT_EQ(ledger.waiting_for(-1), "");
  // A topic nobody in the lockstep reads (a viewer's) needs no match.
  ledger.update("vo", entry(-1, {{"vo/pose", 7, 0}}, {{"imu", 0, 1}}));
  EXPECT_EQ(ledger.waiting_for(-1), "");
}
