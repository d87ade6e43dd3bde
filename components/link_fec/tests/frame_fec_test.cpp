#include "mav_link_fec/frame_fec.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

using mav::link_fec::FecOptions;
using mav::link_fec::FrameAssembler;
using mav::link_fec::FrameEncoder;
using mav::link_fec::Shard;
namespace config = mav::config;

namespace {

std::vector<std::uint8_t> random_frame(std::size_t bytes, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::vector<std::uint8_t> f(bytes);
  for (auto& v : f) v = static_cast<std::uint8_t>(rng() & 0xffu);
  return f;
}

std::string message_of(const FecOptions& o) {
  try {
    o.validate();
  } catch (const config::ConfigError& e) {
    return e.what();
  }
  return "";
}

/// Feeds shards in order; returns every frame handed out.
std::vector<std::vector<std::uint8_t>> feed(FrameAssembler& a, const std::vector<Shard>& shards) {
  std::vector<std::vector<std::uint8_t>> out;
  for (const Shard& s : shards)
    if (auto f = a.add(s)) out.push_back(std::move(*f));
  return out;
}

}  // namespace

TEST(FecOptions, DefaultsValidAndRangesNamed) {
  EXPECT_NO_THROW(FecOptions{}.validate());
  FecOptions o;
  o.shard_payload_bytes = 10;
  EXPECT_NE(message_of(o).find("shard_payload_bytes"), std::string::npos);
  EXPECT_NE(message_of(o).find("[64, 60000]"), std::string::npos) << message_of(o);
  o = {};
  o.parity_ratio = -0.1;
  EXPECT_NE(message_of(o).find("parity_ratio"), std::string::npos);
  o = {};
  o.max_total_shards = 256;
  EXPECT_NE(message_of(o).find("max_total_shards"), std::string::npos);
  o = {};
  o.min_parity_shards = 101;
  EXPECT_NE(message_of(o).find("min_parity_shards"), std::string::npos);
  o = {};
  o.min_parity_shards = 5;
  o.max_total_shards = 5;  // k = 1 + m = 5 would be 6 shards
  EXPECT_NE(message_of(o).find("max_total_shards"), std::string::npos);
}

TEST(FecOptions, FromConfig) {
  const auto node = config::Node::from_string(
      "shard_payload_bytes: 900\nparity_ratio: 0.5\nmin_parity_shards: 1\nmax_total_shards: 100\n", "fec.yaml");
  const FecOptions o = FecOptions::from_config(node);
  EXPECT_EQ(o.shard_payload_bytes, 900u);
  EXPECT_DOUBLE_EQ(o.parity_ratio, 0.5);
  EXPECT_EQ(o.min_parity_shards, 1u);
  EXPECT_EQ(o.max_total_shards, 100u);
  EXPECT_EQ(FecOptions::from_config(config::Node()).shard_payload_bytes, 1150u);
  EXPECT_THROW(FecOptions::from_config(config::Node::from_string("shard_bytes: 900\n", "fec.yaml")), config::ConfigError);
  EXPECT_THROW(FecOptions::from_config(config::Node::from_string("parity_ratio: 5\n", "fec.yaml")), config::ConfigError);
  EXPECT_THROW(FecOptions::from_config(config::Node::from_string("max_total_shards: 1\n", "fec.yaml")), config::ConfigError);
}

TEST(FrameFec, LayoutOfA50kBFrame) {
  const auto l = mav::link_fec::choose_layout(FecOptions{}, 50000);
  EXPECT_EQ(l.data_shards, 44u);
  EXPECT_EQ(l.parity_shards, 11u);
  EXPECT_EQ(l.shard_bytes, 1137u);
  FecOptions o;
  o.parity_ratio = 0.1;
  o.shard_payload_bytes = 1000;
  EXPECT_EQ(mav::link_fec::choose_layout(o, 30000).parity_shards, 3u);  // 0.1 * 30 is 3, not 4
}

TEST(FrameFec, RoundTrip50kBShuffledWithLoss) {
  const auto frame = random_frame(50000, 7);
  const FrameEncoder enc(FecOptions{});
  auto shards = enc.encode(42, frame.data(), frame.size());
  ASSERT_EQ(shards.size(), 55u);
  for (const Shard& s : shards) {
    EXPECT_EQ(s.payload.size(), 1137u);
    EXPECT_EQ(s.data_shards, 44);
    EXPECT_EQ(s.total_shards, 55);
    EXPECT_EQ(s.frame_bytes, 50000u);
  }
  // Systematic: the data shards are the frame itself, the last one zero padded.
  EXPECT_TRUE(std::equal(shards[0].payload.begin(), shards[0].payload.end(), frame.begin()));
  EXPECT_EQ(shards[43].payload.back(), 0);

  std::mt19937 rng(8);
  std::shuffle(shards.begin(), shards.end(), rng);
  shards.resize(55 - 11);  // lose m shards
  FrameAssembler a;
  const auto out = feed(a, shards);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0], frame);
  EXPECT_EQ(a.counters().frames_completed, 1u);
  EXPECT_EQ(a.counters().frames_recovered, 1u);
  EXPECT_EQ(a.counters().shards_accepted, 44u);
  EXPECT_EQ(a.frames_in_flight(), 0u);
}

TEST(FrameFec, OneShardTooFewNeverCompletes) {
  const auto frame = random_frame(50000, 9);
  auto shards = FrameEncoder(FecOptions{}).encode(1, frame.data(), frame.size());
  shards.erase(shards.begin() + 3, shards.begin() + 15);  // 12 > m lost
  FrameAssembler a;
  EXPECT_TRUE(feed(a, shards).empty());
  EXPECT_EQ(a.frames_in_flight(), 1u);
  EXPECT_EQ(a.counters().shards_accepted, 43u);
}

TEST(FrameFec, NoLossNeedsNoRecoveryAndDuplicatesAndLateCounted) {
  const auto frame = random_frame(5000, 10);
  const auto shards = FrameEncoder(FecOptions{}).encode(3, frame.data(), frame.size());
  ASSERT_EQ(shards.size(), 5u + 2u);  // k = 5, m = max(2, ceil(1.25))
  FrameAssembler a;
  EXPECT_FALSE(a.add(shards[0]));
  EXPECT_FALSE(a.add(shards[0]));
  EXPECT_EQ(a.counters().shards_duplicate, 1u);
  std::vector<std::vector<std::uint8_t>> out;
  for (const Shard& s : shards)
    if (auto f = a.add(s)) out.push_back(*f);
  ASSERT_EQ(out.size(), 1u);  // handed out once although all 7 arrive
  EXPECT_EQ(out[0], frame);
  EXPECT_EQ(a.counters().frames_recovered, 0u);
  EXPECT_EQ(a.counters().shards_duplicate, 2u);  // shards[0] a third time
  EXPECT_EQ(a.counters().shards_late, 2u);       // the two parity shards after completion
  EXPECT_FALSE(a.add(shards[6]));
  EXPECT_EQ(a.counters().shards_late, 3u);
  EXPECT_EQ(a.counters().frames_completed, 1u);
}

TEST(FrameFec, InconsistentShardsRejected) {
  const auto frame = random_frame(3000, 11);
  const auto shards = FrameEncoder(FecOptions{}).encode(5, frame.data(), frame.size());  // k 3, n 5, 1000 B
  FrameAssembler a;
  ASSERT_FALSE(a.add(shards[0]));
  auto bad = [&](auto mutate) {
    Shard s = shards[1];
    mutate(s);
    const auto before = a.counters().shards_rejected;
    EXPECT_FALSE(a.add(s));
    return a.counters().shards_rejected - before;
  };
  EXPECT_EQ(bad([](Shard& s) { s.index = 5; }), 1u);
  EXPECT_EQ(bad([](Shard& s) { s.data_shards = 0; }), 1u);
  EXPECT_EQ(bad([](Shard& s) { s.total_shards = 300; }), 1u);
  EXPECT_EQ(bad([](Shard& s) { s.total_shards = 2; s.index = 1; }), 1u);  // n < k
  EXPECT_EQ(bad([](Shard& s) { s.total_shards = 6; }), 1u);              // n differs from the frame's
  EXPECT_EQ(bad([](Shard& s) { s.frame_bytes = 2999; }), 1u);            // frame_bytes differs, same shard size
  EXPECT_EQ(bad([](Shard& s) { s.data_shards = 4; s.frame_bytes = 4000; }), 1u);  // k differs
  EXPECT_EQ(bad([](Shard& s) { s.payload.pop_back(); }), 1u);
  EXPECT_EQ(bad([](Shard& s) { s.payload.clear(); }), 1u);
  EXPECT_EQ(a.counters().shards_rejected, 9u);
  EXPECT_EQ(a.frames_in_flight(), 1u);
  // The frame still completes from good shards.
  EXPECT_FALSE(a.add(shards[4]));
  const auto f = a.add(shards[2]);
  ASSERT_TRUE(f);
  EXPECT_EQ(*f, frame);
}

TEST(FrameFec, OldestIncompleteFrameAbandoned) {
  const FrameEncoder enc(FecOptions{});
  const auto frame = random_frame(2000, 12);  // k 2, n 4
  std::vector<std::vector<Shard>> frames;
  for (std::uint32_t id = 10; id < 14; ++id) frames.push_back(enc.encode(id, frame.data(), frame.size()));
  FrameAssembler a({.max_frames_in_flight = 2});
  a.add(frames[1][0]);  // id 11
  a.add(frames[0][0]);  // id 10
  a.add(frames[2][0]);  // id 12: 3 > 2 in flight, 10 goes
  EXPECT_EQ(a.frames_in_flight(), 2u);
  EXPECT_EQ(a.counters().frames_abandoned, 1u);
  EXPECT_FALSE(a.add(frames[0][1]));  // 10 was abandoned: late
  EXPECT_EQ(a.counters().shards_late, 1u);
  a.add(frames[3][0]);  // id 13: 11 goes
  EXPECT_EQ(a.counters().frames_abandoned, 2u);
  // A frame never seen that is older than everything in flight while full: late, not stored.
  const auto old = enc.encode(5, frame.data(), frame.size());
  EXPECT_FALSE(a.add(old[0]));
  EXPECT_EQ(a.counters().shards_late, 2u);
  EXPECT_EQ(a.frames_in_flight(), 2u);
  const auto f = a.add(frames[3][3]);
  ASSERT_TRUE(f);
  EXPECT_EQ(*f, frame);
  EXPECT_EQ(a.frames_in_flight(), 1u);
  EXPECT_THROW(FrameAssembler({.max_frames_in_flight = 0}), std::invalid_argument);
}

TEST(FrameFec, TinyAndEmptyFrames) {
  const FrameEncoder enc(FecOptions{});
  const std::vector<std::uint8_t> one{0xAB};
  auto shards = enc.encode(1, one.data(), 1);
  ASSERT_EQ(shards.size(), 3u);  // k 1, m 2
  for (const Shard& s : shards) EXPECT_EQ(s.payload.size(), 1u);
  FrameAssembler a;
  auto f = a.add(shards[2]);  // parity alone suffices for k = 1
  ASSERT_TRUE(f);
  EXPECT_EQ(*f, one);
  EXPECT_EQ(a.counters().frames_recovered, 1u);

  const auto empty = enc.encode(2, nullptr, 0);
  ASSERT_EQ(empty.size(), 3u);
  EXPECT_EQ(empty[0].data_shards, 1);
  EXPECT_EQ(empty[0].frame_bytes, 0u);
  for (const Shard& s : empty) EXPECT_TRUE(s.payload.empty());
  f = a.add(empty[1]);
  ASSERT_TRUE(f);
  EXPECT_TRUE(f->empty());
  EXPECT_FALSE(a.add(empty[0]));
  EXPECT_EQ(a.counters().frames_completed, 2u);
  EXPECT_THROW(enc.encode(3, nullptr, 10), std::invalid_argument);
}

TEST(FrameFec, HugeFrameGrowsShardsToFit255) {
  const auto frame = random_frame(1000000, 13);
  const FrameEncoder enc(FecOptions{});
  auto shards = enc.encode(9, frame.data(), frame.size());
  // 870 shards of 1150 B would need 218 parity: k shrinks to 204 (+ 51 = 255).
  ASSERT_EQ(shards.size(), 255u);
  EXPECT_EQ(shards[0].data_shards, 204);
  EXPECT_EQ(shards[0].payload.size(), 4902u);  // ceil(1e6 / 204)
  std::mt19937 rng(14);
  std::shuffle(shards.begin(), shards.end(), rng);
  shards.resize(204);
  FrameAssembler a;
  const auto out = feed(a, shards);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0], frame);

  FecOptions small;
  small.max_total_shards = 10;
  small.min_parity_shards = 3;
  const auto l = mav::link_fec::choose_layout(small, 50000);
  EXPECT_EQ(l.data_shards + l.parity_shards, 10u);  // k 7, m max(3, ceil(1.75)) = 3
  EXPECT_EQ(l.data_shards, 7u);
}

TEST(FrameFec, FrameIdsWrapAround) {
  EXPECT_TRUE(mav::link_fec::frame_id_before(0xFFFFFFFFu, 0u));
  EXPECT_FALSE(mav::link_fec::frame_id_before(0u, 0xFFFFFFFFu));
  EXPECT_TRUE(mav::link_fec::frame_id_before(0xFFFFFFF0u, 5u));
  const FrameEncoder enc(FecOptions{});
  const auto frame = random_frame(2000, 15);
  FrameAssembler a({.max_frames_in_flight = 3});
  const std::uint32_t ids[] = {0xFFFFFFFEu, 0xFFFFFFFFu, 0u, 1u};
  std::vector<std::vector<Shard>> sh;
  for (std::uint32_t id : ids) sh.push_back(enc.encode(id, frame.data(), frame.size()));
  for (const auto& s : sh) a.add(s[0]);
  // 0xFFFFFFFE is the oldest, not 0.
  EXPECT_EQ(a.counters().frames_abandoned, 1u);
  EXPECT_FALSE(a.add(sh[0][1]));
  EXPECT_EQ(a.counters().shards_late, 1u);
  for (std::size_t i = 1; i < 4; ++i) {
    const auto f = a.add(sh[i][1]);
    ASSERT_TRUE(f) << "frame " << ids[i];
    EXPECT_EQ(*f, frame);
  }
  EXPECT_EQ(a.counters().frames_completed, 3u);
}

TEST(FrameFec, StreamUnderTenPercentLoss) {
  // 60 frames of 50 kB, each datagram lost with p = 0.1 (raw mt19937 output: portable).
  const FrameEncoder enc(FecOptions{});
  FrameAssembler a;
  std::mt19937 loss(16);
  int delivered = 0, expected_decodable = 0;
  for (std::uint32_t id = 0; id < 60; ++id) {
    const auto frame = random_frame(50000, 100 + id);
    auto shards = enc.encode(id, frame.data(), frame.size());
    std::vector<Shard> kept;
    for (auto& s : shards)
      if (loss() >= 429496730u) kept.push_back(std::move(s));
    if (kept.size() >= 44) ++expected_decodable;
    for (const auto& f : feed(a, kept)) {
      EXPECT_EQ(f, frame);
      ++delivered;
    }
  }
  EXPECT_EQ(delivered, expected_decodable);
  EXPECT_GE(delivered, 57);  // P(frame lost) = P(Bin(55, 0.1) > 11) = 0.7 %; without FEC 99 %
  EXPECT_LE(a.frames_in_flight(), 8u);
}

TEST(FrameFec, EncoderAndAssemblerAreCopyable) {
  const FrameEncoder enc(FecOptions{});
  const auto frame = random_frame(3000, 18);
  const auto shards = enc.encode(1, frame.data(), frame.size());
  const FrameEncoder copy = enc;
  EXPECT_EQ(copy.encode(1, frame.data(), frame.size())[4].payload, shards[4].payload);
  FrameAssembler a;
  a.add(shards[0]);
  FrameAssembler b = a;
  EXPECT_EQ(b.frames_in_flight(), 1u);
  b.add(shards[3]);
  const auto f = b.add(shards[4]);
  ASSERT_TRUE(f);
  EXPECT_EQ(*f, frame);
  EXPECT_EQ(a.frames_in_flight(), 1u);
}

TEST(FrameFec, ConcurrentEncodeIsConsistent) {
  const FrameEncoder enc(FecOptions{});
  const auto frame = random_frame(20000, 17);
  const auto reference = enc.encode(1, frame.data(), frame.size());
  std::vector<int> ok(4, 0);
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([&, t] {
      for (int r = 0; r < 10; ++r) {
        const auto shards = enc.encode(1, frame.data(), frame.size() - static_cast<std::size_t>(r * 1500));
        if (r == 0 && shards.size() == reference.size() &&
            std::equal(shards.begin(), shards.end(), reference.begin(),
                       [](const Shard& x, const Shard& y) { return x.payload == y.payload; }))
          ++ok[t];
      }
    });
  for (auto& th : threads) th.join();
  EXPECT_EQ(ok, std::vector<int>(4, 1));
}
