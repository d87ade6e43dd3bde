#include <gtest/gtest.h>

#include <random>
#include <string>
#include <vector>

#include "mav_mcap/crc32.hpp"

namespace mav::mcap {
namespace {

// Bit-at-a-time reference (the textbook definition) to check the sliced tables against.
std::uint32_t reference_crc32(const std::uint8_t* p, std::size_t n) {
  std::uint32_t c = 0xFFFFFFFFu;
  for (std::size_t i = 0; i < n; ++i) {
    c ^= p[i];
    for (int k = 0; k < 8; ++k) c = (c & 1u) ? (c >> 1) ^ 0xEDB88320u : c >> 1;
  }
  return c ^ 0xFFFFFFFFu;
}

TEST(Crc32, KnownAnswer) {
  const std::string s = "123456789";
  EXPECT_EQ(crc32(reinterpret_cast<const std::uint8_t*>(s.data()), s.size()), 0xCBF43926u);
  EXPECT_EQ(crc32(nullptr, 0), 0u);
  const std::string fox = "The quick brown fox jumps over the lazy dog";
  EXPECT_EQ(crc32(reinterpret_cast<const std::uint8_t*>(fox.data()), fox.size()), 0x414FA339u);
}

TEST(Crc32, MatchesBitwiseReferenceAndIsIncremental) {
  std::mt19937 rng(3);
  std::vector<std::uint8_t> buf(10007);
  for (auto& b : buf) b = static_cast<std::uint8_t>(rng());
  for (std::size_t n : {0u, 1u, 7u, 8u, 9u, 63u, 64u, 1000u, 10007u}) {
    EXPECT_EQ(crc32(buf.data(), n), reference_crc32(buf.data(), n)) << "n=" << n;
  }
  for (std::size_t split : {0u, 1u, 5u, 4096u, 10006u, 10007u}) {
    Crc32 c;
    c.update(buf.data(), split);
    c.update(buf.data() + split, buf.size() - split);
    EXPECT_EQ(c.value(), crc32(buf)) << "split=" << split;
  }
}

// Lengths around the folding's 64- and 16-byte steps, at every alignment, and splits that leave
// either side shorter than a step: the carry-less-multiply path (inputs of 64 bytes or more on
// an x86-64 with PCLMULQDQ) must give the bitwise reference's value for each.
TEST(Crc32, EveryLengthAndAlignmentMatchesTheReference) {
  std::mt19937 rng(11);
  std::vector<std::uint8_t> buf(4200);
  for (auto& b : buf) b = static_cast<std::uint8_t>(rng());
  for (std::size_t offset = 0; offset < 16; ++offset) {
    for (std::size_t n = 0; n <= 300; ++n) {
      ASSERT_EQ(crc32(buf.data() + offset, n), reference_crc32(buf.data() + offset, n)) << "offset " << offset << " n " << n;
    }
    for (std::size_t n : {1023u, 1024u, 1025u, 4096u, 4183u}) {
      ASSERT_EQ(crc32(buf.data() + offset, n), reference_crc32(buf.data() + offset, n)) << "offset " << offset << " n " << n;
    }
  }
  for (std::size_t split : {3u, 63u, 64u, 65u, 130u, 4000u}) {
    Crc32 c;
    c.update(buf.data(), split);
    c.update(buf.data() + split, buf.size() - split);
    EXPECT_EQ(c.value(), reference_crc32(buf.data(), buf.size())) << "split=" << split;
  }
  std::vector<std::uint8_t> zeros(1000, 0), ones(1000, 0xFF);
  EXPECT_EQ(crc32(zeros), reference_crc32(zeros.data(), zeros.size()));
  EXPECT_EQ(crc32(ones), reference_crc32(ones.data(), ones.size()));
}

}  // namespace
}  // namespace mav::mcap
