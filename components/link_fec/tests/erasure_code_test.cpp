#include "mav_link_fec/erasure_code.hpp"
#include "mav_link_fec/gf256.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>
#include <stdexcept>
#include <vector>

using mav::link_fec::ErasureCode;
using mav::link_fec::ShardView;

namespace {

/// k data + m parity shards of random bytes, encoded.
struct Coded {
  std::vector<std::vector<std::uint8_t>> shards;  // n, data first
};

Coded make_coded(const ErasureCode& code, std::size_t shard_bytes, std::mt19937& rng) {
  std::uniform_int_distribution<int> byte(0, 255);
  Coded c;
  c.shards.assign(code.total_shards(), std::vector<std::uint8_t>(shard_bytes));
  std::vector<const std::uint8_t*> data;
  for (std::size_t j = 0; j < code.data_shards(); ++j) {
    for (auto& v : c.shards[j]) v = static_cast<std::uint8_t>(byte(rng));
    data.push_back(c.shards[j].data());
  }
  std::vector<std::uint8_t*> parity;
  for (std::size_t i = code.data_shards(); i < code.total_shards(); ++i) parity.push_back(c.shards[i].data());
  code.encode(data, shard_bytes, parity);
  return c;
}

/// Decodes from the shards listed in `keep` into fresh buffers; true and equal on success.
bool decode_equals(const ErasureCode& code, const Coded& c, const std::vector<std::size_t>& keep) {
  const std::size_t bytes = c.shards[0].size();
  std::vector<ShardView> present;
  for (std::size_t i : keep) present.push_back({i, c.shards[i].data()});
  std::vector<std::vector<std::uint8_t>> out(code.data_shards(), std::vector<std::uint8_t>(bytes, 0x5a));
  std::vector<std::uint8_t*> ptrs;
  for (auto& o : out) ptrs.push_back(o.data());
  if (!code.decode(present, bytes, ptrs)) return false;
  for (std::size_t j = 0; j < code.data_shards(); ++j)
    if (out[j] != c.shards[j]) return false;
  return true;
}

}  // namespace

TEST(ErasureCode, RejectsBadShape) {
  EXPECT_THROW(ErasureCode(0, 3), std::invalid_argument);
  EXPECT_THROW(ErasureCode(200, 56), std::invalid_argument);
  EXPECT_NO_THROW(ErasureCode(200, 55));
  EXPECT_NO_THROW(ErasureCode(255, 0));
  try {
    ErasureCode(250, 10);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("data_shards 250, parity_shards 10"), std::string::npos) << e.what();
  }
}

TEST(ErasureCode, CauchyEntries) {
  const ErasureCode code(3, 2);
  // C[i][j] = 1 / ((k + i) ^ j): row 0 is 1/3, 1/2, 1/1.
  EXPECT_EQ(code.parity_row(0)[2], 1);
  EXPECT_EQ(mav::link_fec::gf256::mul(code.parity_row(0)[0], 3), 1);
  EXPECT_EQ(mav::link_fec::gf256::mul(code.parity_row(1)[1], 4 ^ 1), 1);
}

TEST(ErasureCode, SmallCodeEverySubsetOfAtLeastK) {
  std::mt19937 rng(1);
  const ErasureCode code(4, 3);
  const Coded c = make_coded(code, 29, rng);
  int decodable = 0;
  for (unsigned mask = 0; mask < (1u << 7); ++mask) {
    std::vector<std::size_t> keep;
    for (std::size_t i = 0; i < 7; ++i)
      if (mask & (1u << i)) keep.push_back(i);
    if (keep.size() >= 4) {
      EXPECT_TRUE(decode_equals(code, c, keep)) << "mask " << mask;
      ++decodable;
    } else {
      EXPECT_FALSE(decode_equals(code, c, keep)) << "mask " << mask;
    }
  }
  EXPECT_EQ(decodable, 35 + 21 + 7 + 1);
}

TEST(ErasureCode, LargeCodeRandomLossPatterns) {
  std::mt19937 rng(2);
  const ErasureCode code(38, 10);
  const Coded c = make_coded(code, 1150, rng);
  std::vector<std::size_t> all(48);
  std::iota(all.begin(), all.end(), 0);
  for (int t = 0; t < 60; ++t) {
    std::shuffle(all.begin(), all.end(), rng);
    const std::size_t lost = static_cast<std::size_t>(t % 11);  // 0..10 lost
    std::vector<std::size_t> keep(all.begin() + static_cast<long>(lost), all.end());
    ASSERT_TRUE(decode_equals(code, c, keep)) << "trial " << t << " lost " << lost;
  }
  // All parity kept, the most data lost.
  std::vector<std::size_t> keep;
  for (std::size_t i = 10; i < 48; ++i) keep.push_back(i);
  EXPECT_TRUE(decode_equals(code, c, keep));
}

TEST(ErasureCode, FewerThanKDistinctFails) {
  std::mt19937 rng(3);
  const ErasureCode code(5, 3);
  const Coded c = make_coded(code, 16, rng);
  EXPECT_FALSE(decode_equals(code, c, {}));
  EXPECT_FALSE(decode_equals(code, c, {0, 1, 2, 7}));
  EXPECT_FALSE(decode_equals(code, c, {0, 1, 1, 7, 7}));  // duplicates do not count twice
  // Out-of-range indices and null pointers are skipped, not dereferenced.
  std::vector<ShardView> present{{0, c.shards[0].data()}, {1, c.shards[1].data()}, {2, nullptr}, {99, c.shards[2].data()},
                                 {6, c.shards[6].data()}};
  std::vector<std::vector<std::uint8_t>> out(5, std::vector<std::uint8_t>(16));
  std::vector<std::uint8_t*> ptrs;
  for (auto& o : out) ptrs.push_back(o.data());
  EXPECT_FALSE(code.decode(present, 16, ptrs));
  present.push_back({5, c.shards[5].data()});
  present.push_back({3, c.shards[3].data()});
  EXPECT_TRUE(code.decode(present, 16, ptrs));
  EXPECT_EQ(out[2], c.shards[2]);
  EXPECT_EQ(out[4], c.shards[4]);
  // Wrong output shape.
  ptrs.pop_back();
  EXPECT_FALSE(code.decode(present, 16, ptrs));
  ptrs.push_back(nullptr);
  EXPECT_FALSE(code.decode(present, 16, ptrs));
}

TEST(ErasureCode, DecodeInPlaceAndNoParity) {
  std::mt19937 rng(4);
  const ErasureCode code(6, 0);
  Coded c = make_coded(code, 8, rng);
  const auto original = c.shards;
  std::vector<ShardView> present;
  std::vector<std::uint8_t*> ptrs;
  for (std::size_t j = 0; j < 6; ++j) {
    present.push_back({j, c.shards[j].data()});
    ptrs.push_back(c.shards[j].data());  // output buffer is the input buffer
  }
  EXPECT_TRUE(code.decode(present, 8, ptrs));
  EXPECT_EQ(c.shards, original);
  present.pop_back();
  EXPECT_FALSE(code.decode(present, 8, ptrs));
}

TEST(ErasureCode, EncodeRejectsWrongBufferCounts) {
  const ErasureCode code(3, 2);
  std::vector<std::uint8_t> b(4);
  std::vector<const std::uint8_t*> data{b.data(), b.data()};
  std::vector<std::uint8_t*> parity{b.data(), b.data()};
  EXPECT_THROW(code.encode(data, 4, parity), std::invalid_argument);
}
