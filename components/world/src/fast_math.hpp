#pragma once
// Polynomial sin/cos and atan2 for the renderer's per-pixel work: branch-light, several times
// faster than libm, and the same on every platform (libm's last bits are not). Accuracy
// ~1e-7 (sincos, |x| < 1e4) and ~1e-6 rad (atan2), far below a pixel. Internal to mav_world.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <numbers>

/// Marks a hot loop to be compiled twice, for AVX2 and for the x86-64 baseline, the right one
/// picked at load time (GCC function multi-versioning). With floating-point contraction off
/// (CMakeLists.txt) both compute the same IEEE operations lane by lane, so the images are
/// bitwise the same on either kind of CPU; only the speed differs. Not under ThreadSanitizer:
/// the ifunc resolver GCC generates runs while the dynamic loader relocates the executable,
/// before TSan's runtime is initialised, and TSan's instrumentation of it crashed every test
/// binary linking mav_world at load (SIGSEGV in libtsan, no output).
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && defined(__linux__) && \
    !defined(MAV_WORLD_NO_MULTIVERSION) && !defined(__SANITIZE_THREAD__)
#define MAV_WORLD_MULTIVERSION __attribute__((target_clones("avx2", "default")))
#else
#define MAV_WORLD_MULTIVERSION
#endif

namespace mav::world::detail {

/// sin(x) and cos(x): Cody-Waite reduction by pi/2 to [-pi/4, pi/4], Taylor polynomials of
/// degree 9 (sin) and 8 (cos) there (truncation < 2e-9), then the quadrant's swap and signs.
/// floor(x) as an int for |x| < 2^31 (cvttss2si and a compare, no libm call or rounding-mode
/// dance on plain SSE2).
inline int floor_to_int(float x) {
  const int i = static_cast<int>(x);
  return i - (x < static_cast<float>(i) ? 1 : 0);
}

inline void fast_sincos(float x, float& s, float& c) {
  constexpr float kTwoOverPi = 0.636619772f;
  constexpr float kPiOver2Hi = 1.5707963705062866f;  // float(pi/2)
  constexpr float kPiOver2Lo = -4.37113900018624e-8f;  // pi/2 - float(pi/2)
  const float q = static_cast<float>(floor_to_int(x * kTwoOverPi + 0.5f));
  const float r = (x - q * kPiOver2Hi) - q * kPiOver2Lo;
  const float r2 = r * r;
  const float sr = r * (1.0f + r2 * (-1.0f / 6 + r2 * (1.0f / 120 + r2 * (-1.0f / 5040 + r2 * (1.0f / 362880)))));
  const float cr = 1.0f + r2 * (-0.5f + r2 * (1.0f / 24 + r2 * (-1.0f / 720 + r2 * (1.0f / 40320))));
  const int quadrant = static_cast<int>(q) & 3;
  const bool swap = (quadrant & 1) != 0;
  const float s0 = swap ? cr : sr;
  const float c0 = swap ? sr : cr;
  s = (quadrant & 2) != 0 ? -s0 : s0;
  c = (quadrant == 1 || quadrant == 2) ? -c0 : c0;
}

/// atan2(y, x) in (-pi, pi]; 0 at the origin. An odd minimax polynomial of degree 11 for
/// atan on [0, 1] (error ~1e-6 rad, so the octant seams are invisible), then the octant.
inline float fast_atan2(float y, float x) {
  const float ax = std::abs(x), ay = std::abs(y);
  const float mx = ax > ay ? ax : ay;
  const float mn = ax > ay ? ay : ax;
  if (mx == 0.0f) return 0.0f;
  const float a = mn / mx;
  const float s = a * a;
  float r = a * (0.99997726f +
                 s * (-0.33262347f + s * (0.19354346f + s * (-0.11643287f + s * (0.05265332f + s * -0.01172120f)))));
  if (ay > ax) r = std::numbers::pi_v<float> * 0.5f - r;
  if (x < 0.0f) r = std::numbers::pi_v<float> - r;
  return y < 0.0f ? -r : r;
}

/// log2(x) for x > 0, exact at powers of two and linear in between (the float's exponent
/// plus its mantissa as the fraction): monotone and continuous, all a mip level needs.
inline float fast_log2(float x) {
  std::uint32_t bits;
  std::memcpy(&bits, &x, sizeof(bits));
  const float exponent = static_cast<float>(static_cast<int>(bits >> 23) - 127);
  std::uint32_t mantissa_bits = (bits & 0x007FFFFFu) | 0x3F800000u;  // [1, 2)
  float mantissa;
  std::memcpy(&mantissa, &mantissa_bits, sizeof(mantissa));
  return exponent + (mantissa - 1.0f);
}

/// 32-bit integer hash (the finaliser of MurmurHash3): decorrelates pixel indices for noise.
inline unsigned hash32(unsigned h) {
  h ^= h >> 16;
  h *= 0x85EBCA6Bu;
  h ^= h >> 13;
  h *= 0xC2B2AE35u;
  h ^= h >> 16;
  return h;
}

}  // namespace mav::world::detail
