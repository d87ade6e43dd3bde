// Fault specs and the outcome of one injected fault on hand-made timelines with known answers.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "mav_evaluation/fault_outcome.hpp"
#include "mav_evaluation/fault_plan.hpp"

namespace mav::evaluation {
namespace {

constexpr std::int64_t kS = 1'000'000'000;

TEST(FaultPlan, ParsesEveryFormAndPrintsItBack) {
  const FaultSpec k = parse_fault("kill:planner@30");
  EXPECT_EQ(k.action, FaultAction::kKill);
  EXPECT_EQ(k.target, "planner");
  EXPECT_FALSE(k.is_host);
  EXPECT_DOUBLE_EQ(k.at_s, 30.0);
  EXPECT_EQ(k.label(), "kill planner");

  const FaultSpec s = parse_fault("stall=3.5:direct_vo@45.5");
  EXPECT_EQ(s.action, FaultAction::kStall);
  EXPECT_DOUBLE_EQ(s.stall_s, 3.5);
  EXPECT_DOUBLE_EQ(s.at_s, 45.5);
  EXPECT_EQ(s.label(), "stall direct_vo 3.5 s");
  EXPECT_DOUBLE_EQ(parse_fault("stall:mapper@1").stall_s, 2.0);

  const FaultSpec h = parse_fault("kill:host=base_station@60");
  EXPECT_TRUE(h.is_host);
  EXPECT_EQ(h.target, "base_station");
  EXPECT_EQ(h.label(), "kill host base_station");
  for (const FaultSpec& f : {k, s, h}) EXPECT_EQ(parse_fault(f.to_string()).label(), f.label());
}

TEST(FaultPlan, RefusesBadSpecsNamingThePart) {
  const auto message = [](const char* text) {
    try {
      parse_fault(text);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  EXPECT_NE(message("explode:planner@3").find("action 'explode'"), std::string::npos);
  EXPECT_NE(message("kill:planner@soon").find("time 'soon'"), std::string::npos);
  EXPECT_NE(message("kill:planner@-1").find("[0, 100000]"), std::string::npos);
  EXPECT_NE(message("stall=0:planner@3").find("stall duration '0'"), std::string::npos);
  EXPECT_NE(message("kill:plan ner@3").find("target 'plan ner'"), std::string::npos);
  EXPECT_NE(message("planner").find("not a fault spec"), std::string::npos);
  EXPECT_NE(message("kill:@3").find("target ''"), std::string::npos);
}

TEST(FaultPlan, TheCampaignKillsEachInTurnThenStallsThenKillsTheHost) {
  const auto plan = fault_campaign_schedule({"a", "b"}, "b", "base", 20.0, 15.0);
  ASSERT_EQ(plan.size(), 4u);
  EXPECT_EQ(plan[0].to_string(), "kill:a@20");
  EXPECT_EQ(plan[1].to_string(), "kill:b@35");
  EXPECT_EQ(plan[2].to_string(), "stall=2:b@50");
  EXPECT_EQ(plan[3].to_string(), "kill:host=base@65");
}

/// 1.5 m/s until the fault at 10 s, braking to a hover over 1 s, back to speed after resuming.
FaultTimeline timeline(std::int64_t resume_t_ns) {
  FaultTimeline tl;
  for (std::int64_t t = 0; t <= 30 * kS; t += kS / 20) {
    double v = 1.5;
    if (t > 10 * kS && t < resume_t_ns) v = std::max(0.0, 1.5 - 1.5 * static_cast<double>(t - 10 * kS) / kS);
    tl.truth.push_back({t, v, false});
    // Commands at 20 Hz flying the trajectory of the frame 0.1 s before; none while down.
    if (t <= 10 * kS || t >= resume_t_ns) tl.commands.push_back({t, t - kS / 10});
  }
  for (std::int64_t t = 0; t <= 30 * kS; t += kS) {
    // "planner" since 0 s; killed at 10 s; its new instance beats from 11.3 s on.
    if (t <= 10 * kS) tl.beats.push_back({t, "planner", static_cast<std::uint64_t>(t / 1'000'000)});
    if (t >= 12 * kS) tl.beats.push_back({t - 700'000'000, "planner", static_cast<std::uint64_t>((t - 11 * kS) / 1'000'000)});
    tl.beats.push_back({t, "sensors", static_cast<std::uint64_t>(t / 1'000'000)});
  }
  return tl;
}

TEST(FaultOutcome, AKillRejoinsResumesAndIsSafe) {
  const FaultTimeline tl = timeline(12'500'000'000);
  const FaultOutcome o = evaluate_fault(tl, parse_fault("kill:planner@10"), {"planner"}, 10 * kS, 10 * kS);
  EXPECT_NEAR(o.rejoin_s, 1.3, 1e-9);  // the first beat with a lower uptime
  // The first command after 10 s whose trajectory's frame is newer than 10 s: at 12.5 s (frame 12.4 s).
  EXPECT_NEAR(o.resume_s, 2.5, 1e-9);
  EXPECT_DOUBLE_EQ(o.speed_at_fault_mps, 1.5);
  EXPECT_DOUBLE_EQ(o.max_speed_while_down_mps, 0.0);  // from 12 s (2 s brake delay) it hovered
  EXPECT_EQ(o.contacts, 0u);
  EXPECT_TRUE(o.passed());
  EXPECT_FALSE(o.passed(2.0));
}

TEST(FaultOutcome, CommandsOnOldFramesDoNotCountAsResumed) {
  FaultTimeline tl = timeline(20 * kS);
  // A command right after the fault still flying a pre-fault trajectory: the chain is not back.
  tl.commands.push_back({10 * kS + kS / 2, 9 * kS});
  std::sort(tl.commands.begin(), tl.commands.end(), [](auto& a, auto& b) { return a.t_ns < b.t_ns; });
  const FaultOutcome o = evaluate_fault(tl, parse_fault("kill:planner@10"), {"planner"}, 10 * kS, 10 * kS);
  EXPECT_NEAR(o.resume_s, 10.0, 1e-9);
  EXPECT_FALSE(o.passed());
}

TEST(FaultOutcome, NeverResumedIsNaNAndContactsInTheWindowCount) {
  FaultTimeline tl = timeline(100 * kS);
  tl.contact_t_ns = {5 * kS, 15 * kS, 25 * kS};  // before, in, after the 12 s give-up window
  tl.intervention_t_ns = {16 * kS};
  const FaultOutcome o = evaluate_fault(tl, parse_fault("kill:planner@10"), {"planner", "ghost"}, 10 * kS, 10 * kS);
  EXPECT_TRUE(std::isnan(o.resume_s));
  EXPECT_TRUE(std::isnan(o.rejoin_s));  // "ghost" never beat
  EXPECT_EQ(o.contacts, 1u);
  EXPECT_EQ(o.interventions, 1u);
  EXPECT_NEAR(o.window_s, 12.0, 1e-9);
  EXPECT_FALSE(o.passed());
}

TEST(FaultOutcome, AStallCountsFromTheContinueAndAnyBeatAfterIt) {
  const FaultTimeline tl = timeline(13 * kS);
  // sensors stalled 10..12 s: its uptime never restarts, its first beat after 12 s is at 13 s.
  const FaultOutcome o = evaluate_fault(tl, parse_fault("stall:sensors@10"), {"sensors"}, 10 * kS, 12 * kS);
  EXPECT_NEAR(o.rejoin_s, 1.0, 1e-9);
  EXPECT_NEAR(o.resume_s, 1.0, 1e-9);  // the command at 13 s flies the 12.9 s frame
  EXPECT_TRUE(o.passed());
}

}  // namespace
}  // namespace mav::evaluation
