// The decimator keeps the newest value per key: a slow consumer holds at most one per key and
// always gets the latest; the sequence-numbered slot tells a reader whether anything is new.
#include <gtest/gtest.h>

#include <atomic>
#include <string>
#include <thread>

#include "mav_viewer/newest_per_key.hpp"

using mav::viewer::LatestSample;
using mav::viewer::NewestPerKey;

TEST(NewestPerKey, KeepsTheNewestValuePerKeyAndCountsTheReplaced) {
  NewestPerKey<int, std::string> d;
  for (int i = 1; i <= 5; ++i) d.offer(1, "a" + std::to_string(i));
  EXPECT_FALSE(d.offer(2, "b1"));
  EXPECT_TRUE(d.offer(2, "b2"));
  EXPECT_EQ(d.pending(), 2u);
  const auto out = d.take_all();
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0], (std::pair<int, std::string>{1, "a5"}));
  EXPECT_EQ(out[1], (std::pair<int, std::string>{2, "b2"}));
  EXPECT_EQ(d.offered(), 7u);
  EXPECT_EQ(d.replaced(), 5u);
  EXPECT_TRUE(d.take_all().empty());
  d.offer(3, "c");
  EXPECT_EQ(d.take(3), "c");
  EXPECT_EQ(d.take(3), std::nullopt);
}

TEST(NewestPerKey, ASlowConsumerNeverHoldsMoreThanOnePerKeyAndEndsOnTheLast) {
  NewestPerKey<int, int> d;
  constexpr int kValues = 20000;
  std::atomic<bool> done{false};
  std::size_t max_pending = 0;
  int last_seen[2] = {-1, -1};
  std::thread consumer([&] {
    while (true) {
      const bool finished = done.load();
      max_pending = std::max(max_pending, d.pending());
      for (const auto& [k, v] : d.take_all()) {
        EXPECT_GT(v, last_seen[k]);  // never an older value after a newer one
        last_seen[k] = v;
      }
      if (finished) break;
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
  });
  for (int i = 0; i < kValues; ++i) d.offer(i % 2, i);
  done = true;
  consumer.join();
  EXPECT_LE(max_pending, 2u);
  EXPECT_EQ(last_seen[0], kValues - 2);
  EXPECT_EQ(last_seen[1], kValues - 1);
  EXPECT_EQ(d.offered(), static_cast<std::uint64_t>(kValues));
}

TEST(LatestSample, TakeNewerReportsEachSampleOnceAndSkipsTheOverwritten) {
  LatestSample<int> s;
  std::uint64_t seen = 0;
  EXPECT_EQ(s.take_newer(seen), std::nullopt);
  s.put(1);
  s.put(2);
  EXPECT_EQ(s.take_newer(seen), 2);
  EXPECT_EQ(seen, 2u);
  EXPECT_EQ(s.take_newer(seen), std::nullopt);
  s.put(3);
  const auto [v, seq] = s.snapshot();
  EXPECT_EQ(v, 3);
  EXPECT_EQ(seq, 3u);
  EXPECT_EQ(s.take_newer(seen), 3);
  EXPECT_EQ(s.get(), 3);
}
