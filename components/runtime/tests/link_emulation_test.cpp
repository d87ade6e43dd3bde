// The link model with known answers: long-run loss and burst length of both loss models, delay
// and jitter bounds, the rate cap's serialisation times and tail drop, and the spec parser.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <vector>

#include "mav_runtime/link_emulation.hpp"

using mav::runtime::LinkDecision;
using mav::runtime::LinkDrop;
using mav::runtime::LinkEmulationOptions;
using mav::runtime::LinkModel;
using mav::runtime::LinkSpecError;
using mav::runtime::parse_link_spec;
using mav::runtime::to_link_spec;

namespace {

constexpr std::int64_t kMs = 1'000'000;

/// Loss pattern of `n` datagrams sent 1 ms apart.
std::vector<bool> loss_pattern(const LinkEmulationOptions& o, int n) {
  LinkModel link(o);
  std::vector<bool> lost;
  for (int i = 0; i < n; ++i) lost.push_back(link.on_datagram(i * kMs, 100).drop == LinkDrop::kLoss);
  return lost;
}

double loss_fraction(const std::vector<bool>& lost) {
  return static_cast<double>(std::count(lost.begin(), lost.end(), true)) / static_cast<double>(lost.size());
}

double mean_burst(const std::vector<bool>& lost) {
  int bursts = 0, losses = 0;
  for (std::size_t i = 0; i < lost.size(); ++i) {
    if (!lost[i]) continue;
    ++losses;
    if (i == 0 || !lost[i - 1]) ++bursts;
  }
  return bursts == 0 ? 0.0 : static_cast<double>(losses) / bursts;
}

LinkEmulationOptions options(double loss, double burst, std::uint64_t seed = 1) {
  LinkEmulationOptions o;
  o.loss_percent = loss;
  o.burst = burst;
  o.seed = seed;
  return o;
}

std::string error_of(const std::string& spec) {
  try {
    parse_link_spec(spec);
  } catch (const LinkSpecError& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace

TEST(LinkModel, IndependentLossHitsItsRateWithBernoulliBursts) {
  const auto lost = loss_pattern(options(10, 1), 200'000);
  EXPECT_NEAR(loss_fraction(lost), 0.10, 0.005);
  EXPECT_NEAR(mean_burst(lost), 1.0 / 0.9, 0.02);  // runs of a Bernoulli process: 1 / (1 - p)
}

TEST(LinkModel, GilbertLossHitsItsRateAndMeanBurst) {
  for (const double burst : {3.0, 10.0}) {
    const auto lost = loss_pattern(options(10, burst), 200'000);
    EXPECT_NEAR(loss_fraction(lost), 0.10, 0.01) << burst;
    EXPECT_NEAR(mean_burst(lost), burst, burst * 0.04) << burst;
  }
  const auto heavy = loss_pattern(options(30, 4), 200'000);
  EXPECT_NEAR(loss_fraction(heavy), 0.30, 0.015);
  EXPECT_NEAR(mean_burst(heavy), 4.0, 0.15);
}

TEST(LinkModel, SeededAndDeterministic) {
  EXPECT_EQ(loss_pattern(options(20, 3, 7), 5000), loss_pattern(options(20, 3, 7), 5000));
  EXPECT_NE(loss_pattern(options(20, 3, 7), 5000), loss_pattern(options(20, 3, 8), 5000));
  // The jitter draws have their own stream: adding jitter keeps a seed's loss pattern.
  LinkEmulationOptions jittered = options(20, 3, 7);
  jittered.delay_ms = 10;
  jittered.jitter_ms = 5;
  EXPECT_EQ(loss_pattern(jittered, 5000), loss_pattern(options(20, 3, 7), 5000));
}

TEST(LinkModel, NoLossAndTotalLoss) {
  EXPECT_EQ(loss_fraction(loss_pattern(options(0, 1), 1000)), 0.0);
  EXPECT_EQ(loss_fraction(loss_pattern(options(100, 1), 1000)), 1.0);
  EXPECT_EQ(loss_fraction(loss_pattern(options(100, 5), 1000)), 1.0);
}

TEST(LinkModel, DelayWithJitterStaysInItsBoundsAndSpansThem) {
  LinkEmulationOptions o;
  o.delay_ms = 20;
  o.jitter_ms = 5;
  LinkModel link(o);
  double min_ms = 1e9, max_ms = 0, sum_ms = 0;
  const int n = 2000;
  for (int i = 0; i < n; ++i) {
    const std::int64_t t = i * 1000 * kMs;  // 1 s apart: never held back by the previous one
    const LinkDecision d = link.on_datagram(t, 200);
    ASSERT_FALSE(d.dropped());
    const double delay_ms = static_cast<double>(d.leave_ns - t) / kMs;
    min_ms = std::min(min_ms, delay_ms);
    max_ms = std::max(max_ms, delay_ms);
    sum_ms += delay_ms;
  }
  EXPECT_GE(min_ms, 15.0);
  EXPECT_LE(max_ms, 25.0);
  EXPECT_LT(min_ms, 15.1);  // uniform over the whole interval
  EXPECT_GT(max_ms, 24.9);
  EXPECT_NEAR(sum_ms / n, 20.0, 0.2);
}

TEST(LinkModel, JitterNeverReorders) {
  LinkEmulationOptions o;
  o.delay_ms = 20;
  o.jitter_ms = 10;
  LinkModel link(o);
  std::int64_t previous = 0;
  for (int i = 0; i < 5000; ++i) {
    const LinkDecision d = link.on_datagram(i * 100'000, 200);  // 0.1 ms apart, far below the jitter
    ASSERT_GE(d.leave_ns, previous);
    ASSERT_GE(d.leave_ns, i * 100'000 + 10 * kMs);
    previous = d.leave_ns;
  }
}

TEST(LinkModel, RateCapSerialisesBackToBackDatagrams) {
  // 10 datagrams of 1250 B = 100 kbit at 10 Mbit/s: one leaves every 1 ms, the last at 10 ms.
  LinkEmulationOptions o;
  o.rate_mbps = 10;
  LinkModel link(o);
  for (int k = 1; k <= 10; ++k) EXPECT_EQ(link.on_datagram(0, 1250).leave_ns, k * kMs) << k;
  // After the link went idle a datagram leaves one serialisation time after it was sent.
  EXPECT_EQ(link.on_datagram(100 * kMs, 1250).leave_ns, 101 * kMs);

  // N bytes at R Mbit/s, then the propagation delay: leave at N * 8 / R + delay.
  o.delay_ms = 20;
  LinkModel delayed(o);
  std::int64_t last = 0;
  for (int k = 0; k < 100; ++k) last = delayed.on_datagram(0, 1000).leave_ns;
  EXPECT_EQ(last, 100'000LL * 8 * 1000 / 10 + 20 * kMs);  // 100 kB at 10 Mbit/s = 80 ms
}

TEST(LinkModel, FullQueueTailDrops) {
  LinkEmulationOptions o;
  o.rate_mbps = 1;  // 1000 B take 8 ms
  o.queue_limit_bytes = 65'536;
  LinkModel link(o);
  int accepted = 0;
  for (int k = 0; k < 100; ++k) accepted += link.on_datagram(0, 1000).dropped() ? 0 : 1;
  EXPECT_EQ(accepted, 65);  // 65 * 1000 B fit under 65536 B, the 66th does not
  EXPECT_EQ(link.stats().queue_drops, 35u);
  // At 4 ms 500 B are out: 64500 + 1000 B fit, a second datagram does not.
  EXPECT_FALSE(link.on_datagram(4 * kMs, 1000).dropped());
  EXPECT_TRUE(link.on_datagram(4 * kMs, 1000).dropped());
  EXPECT_FALSE(link.on_datagram(12 * kMs, 1000).dropped());  // 1000 B more sent: room for one
  EXPECT_EQ(link.stats().datagrams, 103u);
  EXPECT_EQ(link.stats().queue_drops, 36u);
}

TEST(LinkModel, OutageLosesEverythingInItsWindowOnly) {
  LinkEmulationOptions o;
  o.outage_at_s = 0.010;  // from 10 ms after the first datagram, for 5 ms
  o.outage_s = 0.005;
  EXPECT_TRUE(o.enabled());
  LinkModel link(o);
  std::vector<LinkDrop> drops;
  for (int i = 0; i < 20; ++i) drops.push_back(link.on_datagram(1000 * kMs + i * kMs, 100).drop);
  for (int i = 0; i < 20; ++i) {
    EXPECT_EQ(drops[static_cast<std::size_t>(i)], i >= 10 && i < 15 ? LinkDrop::kOutage : LinkDrop::kNone) << i;
  }
  EXPECT_EQ(link.stats().outage_drops, 5u);
  EXPECT_EQ(link.stats().lost, 0u);
}

TEST(LinkSpec, ParsesAnySubsetAndReadsBack) {
  const auto o = parse_link_spec("loss=10,delay_ms=20,jitter_ms=5,rate_mbps=10,burst=3,seed=9,queue_bytes=100000");
  EXPECT_EQ(o.loss_percent, 10);
  EXPECT_EQ(o.delay_ms, 20);
  EXPECT_EQ(o.jitter_ms, 5);
  EXPECT_EQ(o.rate_mbps, 10);
  EXPECT_EQ(o.burst, 3);
  EXPECT_EQ(o.seed, 9u);
  EXPECT_EQ(o.queue_limit_bytes, 100000u);
  EXPECT_EQ(to_link_spec(o), "loss=10,burst=3,delay_ms=20,jitter_ms=5,rate_mbps=10,queue_bytes=100000,seed=9");
  EXPECT_EQ(to_link_spec(parse_link_spec(to_link_spec(o))), to_link_spec(o));
  EXPECT_EQ(parse_link_spec(" delay_ms = 2.5 ").delay_ms, 2.5);
  EXPECT_FALSE(parse_link_spec("off").enabled());
  EXPECT_FALSE(parse_link_spec("").enabled());
  EXPECT_EQ(to_link_spec(parse_link_spec("off")), "off");
  EXPECT_TRUE(parse_link_spec("loss=0.5").enabled());
  const auto cut = parse_link_spec("outage_at_s=20,outage_s=2");
  EXPECT_EQ(cut.outage_at_s, 20);
  EXPECT_EQ(cut.outage_s, 2);
  EXPECT_TRUE(cut.enabled());
  EXPECT_EQ(to_link_spec(cut), "outage_at_s=20,outage_s=2");
}

TEST(LinkSpec, ErrorsNameTheItemAndListTheAllowedForms) {
  const std::string help = "expected 'off' or comma-separated key=value items, any subset: loss=[0, 100] percent";
  const std::string unknown = error_of("los=10");
  EXPECT_NE(unknown.find("link spec 'los=10': unknown key 'los'; " + help), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("rate_mbps=[0, 100000] (0: unlimited)"), std::string::npos) << unknown;
  EXPECT_NE(error_of("loss=abc").find("loss='abc' is not a number"), std::string::npos);
  EXPECT_NE(error_of("loss=120").find("loss=120 is outside [0, 100]"), std::string::npos);
  EXPECT_NE(error_of("delay_ms=-1").find("delay_ms=-1 is outside [0, 10000]"), std::string::npos);
  EXPECT_NE(error_of("jitter_ms=5").find("jitter_ms=5 exceeds delay_ms=0"), std::string::npos);
  EXPECT_NE(error_of("loss").find("item 'loss' is not key=value"), std::string::npos);
  EXPECT_NE(error_of("loss=1,loss=2").find("key 'loss' given twice"), std::string::npos);
  EXPECT_NE(error_of("loss=1,").find("empty item"), std::string::npos);
  EXPECT_NE(error_of("loss=90,burst=2").find("burst=2 is too short for loss=90"), std::string::npos);
  EXPECT_NE(error_of("seed=-3").find("seed='-3' is not an integer >= 0"), std::string::npos);
  EXPECT_NE(error_of("outage_s=-2").find("outage_s=-2 is outside [0, 1e+06]"), std::string::npos)
      << error_of("outage_s=-2");
  EXPECT_NE(error_of("queue_bytes=1500").find("queue_bytes=1500 is outside [65536, 1000000000]"),
            std::string::npos);
  EXPECT_NE(error_of("loss=nan").find("loss='nan' is not a number"), std::string::npos);
  try {
    parse_link_spec("burst=0");
    FAIL();
  } catch (const LinkSpecError& e) {
    EXPECT_EQ(e.reason(), "burst=0 is outside [1, 1000]");
  }
}

TEST(LinkOptions, ValidateNamesTheField) {
  LinkEmulationOptions o;
  o.delay_ms = -5;
  try {
    o.validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "link emulation: delay_ms=-5 is outside [0, 10000]");
  }
  o.delay_ms = 0;
  o.loss_percent = 50;
  EXPECT_NO_THROW(o.validate());
  EXPECT_THROW(LinkModel(options(101, 1)), std::invalid_argument);
}
