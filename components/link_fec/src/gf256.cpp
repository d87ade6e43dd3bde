#include "mav_link_fec/gf256.hpp"

#include <array>
#include <cstring>
#include <stdexcept>

namespace mav::link_fec::gf256 {

namespace {

/// exp has 512 entries so that exp[log a + log b] needs no "mod 255"; the full 256 x 256
/// product table makes the region loops one lookup per byte (a row per coefficient, 64 KiB,
/// read-only and shared by all threads).
struct Tables {
  std::array<std::uint8_t, 512> exp{};
  std::array<std::uint8_t, 256> log{};
  std::array<std::array<std::uint8_t, 256>, 256> product{};
};

constexpr Tables build_tables() {
  Tables t;
  unsigned x = 1;
  for (unsigned i = 0; i < 255; ++i) {
    t.exp[i] = static_cast<std::uint8_t>(x);
    t.log[x] = static_cast<std::uint8_t>(i);
    x <<= 1;
    if (x & 0x100u) x ^= kPolynomial;
  }
  for (unsigned i = 255; i < 512; ++i) t.exp[i] = t.exp[i - 255];
  for (unsigned a = 1; a < 256; ++a)
    for (unsigned b = 1; b < 256; ++b) t.product[a][b] = t.exp[t.log[a] + t.log[b]];
  return t;
}

// Built by the compiler: immutable, no initialisation order or thread-safety question.
constexpr Tables kTables = build_tables();

}  // namespace

std::uint8_t mul(std::uint8_t a, std::uint8_t b) { return kTables.product[a][b]; }

std::uint8_t div(std::uint8_t a, std::uint8_t b) {
  if (b == 0) throw std::domain_error("gf256::div: division by zero");
  if (a == 0) return 0;
  return kTables.exp[kTables.log[a] + 255u - kTables.log[b]];
}

std::uint8_t inv(std::uint8_t a) {
  if (a == 0) throw std::domain_error("gf256::inv: zero has no inverse");
  return kTables.exp[255u - kTables.log[a]];
}

std::uint8_t exp(unsigned e) { return kTables.exp[e % 255u]; }

unsigned log(std::uint8_t a) {
  if (a == 0) throw std::domain_error("gf256::log: log of zero is undefined");
  return kTables.log[a];
}

void mul_add_region(std::uint8_t* dst, const std::uint8_t* src, std::uint8_t coef, std::size_t n) {
  if (coef == 0 || n == 0) return;
  if (coef == 1) {
    // Plain XOR: the compiler vectorises this loop.
    for (std::size_t i = 0; i < n; ++i) dst[i] ^= src[i];
    return;
  }
  const std::uint8_t* row = kTables.product[coef].data();
  std::size_t i = 0;
  // Eight lookups per 64-bit load/store: fewer loop branches and memory operations on dst.
  for (; i + 8 <= n; i += 8) {
    std::uint64_t s, d;
    std::memcpy(&s, src + i, 8);
    std::memcpy(&d, dst + i, 8);
    std::uint64_t p = 0;
    for (int b = 0; b < 8; ++b) p |= static_cast<std::uint64_t>(row[(s >> (8 * b)) & 0xffu]) << (8 * b);
    d ^= p;
    std::memcpy(dst + i, &d, 8);
  }
  for (; i < n; ++i) dst[i] ^= row[src[i]];
}

void mul_region(std::uint8_t* dst, const std::uint8_t* src, std::uint8_t coef, std::size_t n) {
  if (n == 0) return;
  if (coef == 0) {
    std::memset(dst, 0, n);
    return;
  }
  if (coef == 1) {
    if (dst != src) std::memmove(dst, src, n);
    return;
  }
  const std::uint8_t* row = kTables.product[coef].data();
  for (std::size_t i = 0; i < n; ++i) dst[i] = row[src[i]];
}

}  // namespace mav::link_fec::gf256
