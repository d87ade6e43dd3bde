#pragma once
// Arithmetic in GF(2^8) with the primitive polynomial x^8 + x^4 + x^3 + x^2 + 1 (0x11d), the
// field of the Reed-Solomon erasure code (erasure_code.hpp). Addition is XOR; multiplication
// goes through log/exp tables; the bulk operation mul_add_region is the code's hot loop.
#include <cstddef>
#include <cstdint>

namespace mav::link_fec::gf256 {

/// The reduction polynomial, including the x^8 term.
inline constexpr unsigned kPolynomial = 0x11d;

/// a + b (= a - b) in GF(2^8).
constexpr std::uint8_t add(std::uint8_t a, std::uint8_t b) { return static_cast<std::uint8_t>(a ^ b); }

/// a * b.
std::uint8_t mul(std::uint8_t a, std::uint8_t b);
/// a / b; throws std::domain_error when b == 0.
std::uint8_t div(std::uint8_t a, std::uint8_t b);
/// 1 / a; throws std::domain_error when a == 0.
std::uint8_t inv(std::uint8_t a);
/// 2^e (the generator 2 is primitive for 0x11d), e taken mod 255.
std::uint8_t exp(unsigned e);
/// log_2(a) in [0, 254]; throws std::domain_error when a == 0.
unsigned log(std::uint8_t a);

/// dst[i] ^= coef * src[i] for i < n. src and dst must not partially overlap (equal is fine).
void mul_add_region(std::uint8_t* dst, const std::uint8_t* src, std::uint8_t coef, std::size_t n);
/// dst[i] = coef * src[i] for i < n (same overlap rule).
void mul_region(std::uint8_t* dst, const std::uint8_t* src, std::uint8_t coef, std::size_t n);

}  // namespace mav::link_fec::gf256
