#include "mav_link_fec/gf256.hpp"

#include <gtest/gtest.h>

#include <random>
#include <stdexcept>
#include <vector>

namespace gf = mav::link_fec::gf256;

namespace {

/// Carry-less "Russian peasant" product reduced by 0x11d: the reference for the tables.
std::uint8_t slow_mul(std::uint8_t a, std::uint8_t b) {
  unsigned x = a, y = b, r = 0;
  while (y) {
    if (y & 1u) r ^= x;
    y >>= 1;
    x <<= 1;
    if (x & 0x100u) x ^= gf::kPolynomial;
  }
  return static_cast<std::uint8_t>(r);
}

}  // namespace

TEST(Gf256, KnownValues) {
  EXPECT_EQ(gf::mul(2, 128), 0x1d);  // x * x^7 = x^8 = x^4 + x^3 + x^2 + 1
  EXPECT_EQ(gf::mul(3, 7), 9);       // (x+1)(x^2+x+1) = x^3 + 1
  EXPECT_EQ(gf::mul(0, 77), 0);
  EXPECT_EQ(gf::mul(1, 77), 77);
  EXPECT_EQ(gf::exp(8), 0x1d);
  EXPECT_EQ(gf::exp(255), 1);
  EXPECT_EQ(gf::log(2), 1u);
  EXPECT_EQ(gf::add(0x53, 0xca), 0x99);
}

TEST(Gf256, AllPairsMatchReferenceAndInvert) {
  for (unsigned a = 0; a < 256; ++a)
    for (unsigned b = 0; b < 256; ++b) {
      const auto x = static_cast<std::uint8_t>(a), y = static_cast<std::uint8_t>(b);
      const std::uint8_t p = gf::mul(x, y);
      ASSERT_EQ(p, slow_mul(x, y)) << a << " * " << b;
      ASSERT_EQ(p, gf::mul(y, x));
      if (b != 0) {
        ASSERT_EQ(gf::div(p, y), x) << a << " * " << b << " / " << b;
        ASSERT_EQ(gf::mul(gf::div(x, y), y), x);
      }
    }
}

TEST(Gf256, InverseAndGenerator) {
  std::vector<bool> seen(256, false);
  for (unsigned e = 0; e < 255; ++e) {
    const std::uint8_t v = gf::exp(e);
    ASSERT_FALSE(seen[v]) << "2 is not primitive: 2^" << e << " repeats";
    seen[v] = true;
    EXPECT_EQ(gf::log(v), e);
  }
  for (unsigned a = 1; a < 256; ++a) EXPECT_EQ(gf::mul(static_cast<std::uint8_t>(a), gf::inv(static_cast<std::uint8_t>(a))), 1) << a;
  EXPECT_THROW(gf::inv(0), std::domain_error);
  EXPECT_THROW(gf::div(5, 0), std::domain_error);
  EXPECT_THROW(gf::log(0), std::domain_error);
}

TEST(Gf256, AssociativeAndDistributiveSample) {
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> byte(0, 255);
  for (int t = 0; t < 20000; ++t) {
    const auto a = static_cast<std::uint8_t>(byte(rng)), b = static_cast<std::uint8_t>(byte(rng)),
               c = static_cast<std::uint8_t>(byte(rng));
    ASSERT_EQ(gf::mul(a, gf::add(b, c)), gf::add(gf::mul(a, b), gf::mul(a, c)));
    ASSERT_EQ(gf::mul(gf::mul(a, b), c), gf::mul(a, gf::mul(b, c)));
  }
}

TEST(Gf256, RegionsMatchScalarForEveryCoefficient) {
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> byte(0, 255);
  const std::size_t n = 37;  // not a multiple of 8: exercises the tail loop
  std::vector<std::uint8_t> src(n), dst0(n);
  for (auto& v : src) v = static_cast<std::uint8_t>(byte(rng));
  for (auto& v : dst0) v = static_cast<std::uint8_t>(byte(rng));
  for (unsigned c = 0; c < 256; ++c) {
    const auto coef = static_cast<std::uint8_t>(c);
    std::vector<std::uint8_t> acc = dst0, set(n, 0xAA);
    gf::mul_add_region(acc.data(), src.data(), coef, n);
    gf::mul_region(set.data(), src.data(), coef, n);
    for (std::size_t i = 0; i < n; ++i) {
      ASSERT_EQ(acc[i], dst0[i] ^ gf::mul(coef, src[i])) << "coef " << c << " byte " << i;
      ASSERT_EQ(set[i], gf::mul(coef, src[i])) << "coef " << c << " byte " << i;
    }
    std::vector<std::uint8_t> in_place = src;
    gf::mul_region(in_place.data(), in_place.data(), coef, n);
    ASSERT_EQ(in_place, set);
  }
}
