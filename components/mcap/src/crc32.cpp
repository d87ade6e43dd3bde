#include "mav_mcap/crc32.hpp"

#include <array>
#include <cstring>

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#include <immintrin.h>
#define MAV_MCAP_CRC_CLMUL 1
#endif

namespace mav::mcap {

namespace {

using Tables = std::array<std::array<std::uint32_t, 256>, 8>;

// tables[0] is the classic byte-at-a-time table; tables[k][b] is the CRC of byte b followed by k
// zero bytes, which lets update() fold 8 input bytes per step (slicing-by-8).
constexpr Tables make_tables() {
  Tables t{};
  for (std::uint32_t i = 0; i < 256; ++i) {
    std::uint32_t c = i;
    for (int k = 0; k < 8; ++k) c = (c & 1u) ? (0xEDB88320u ^ (c >> 1)) : (c >> 1);
    t[0][i] = c;
  }
  for (std::uint32_t i = 0; i < 256; ++i) {
    for (std::size_t k = 1; k < 8; ++k) t[k][i] = (t[k - 1][i] >> 8) ^ t[0][t[k - 1][i] & 0xFFu];
  }
  return t;
}

constexpr Tables kTables = make_tables();

std::uint32_t load_le32(const std::uint8_t* p) {
  return static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) |
         (static_cast<std::uint32_t>(p[2]) << 16) | (static_cast<std::uint32_t>(p[3]) << 24);
}

std::uint32_t update_tables(std::uint32_t c, const std::uint8_t* data, std::size_t size) {
  const auto& t = kTables;
  while (size >= 8) {
    const std::uint32_t lo = load_le32(data) ^ c;
    const std::uint32_t hi = load_le32(data + 4);
    c = t[7][lo & 0xFFu] ^ t[6][(lo >> 8) & 0xFFu] ^ t[5][(lo >> 16) & 0xFFu] ^ t[4][lo >> 24] ^
        t[3][hi & 0xFFu] ^ t[2][(hi >> 8) & 0xFFu] ^ t[1][(hi >> 16) & 0xFFu] ^ t[0][hi >> 24];
    data += 8;
    size -= 8;
  }
  while (size-- > 0) c = (c >> 8) ^ t[0][(c ^ *data++) & 0xFFu];
  return c;
}

#ifdef MAV_MCAP_CRC_CLMUL
// Carry-less multiplication folding (Gopal et al., "Fast CRC Computation for Generic Polynomials
// Using PCLMULQDQ Instruction", Intel 2009): four 128-bit lanes are folded forward over 64 bytes
// at a time (x^(4*128 +- 32) mod P), then onto one lane (x^(128 +- 32) mod P). The 128-bit value
// left is, modulo P, the message so far; instead of the paper's Barrett reduction its 16 bytes
// go through the tables from a zero state, which gives the same register.
constexpr std::uint64_t kFold4Low = 0x154442bd4u, kFold4High = 0x1c6e41596u;
constexpr std::uint64_t kFold1Low = 0x1751997d0u, kFold1High = 0x0ccaa009eu;

__attribute__((target("pclmul,sse4.1"))) __m128i fold(__m128i x, __m128i k, __m128i next) {
  return _mm_xor_si128(_mm_xor_si128(_mm_clmulepi64_si128(x, k, 0x00), _mm_clmulepi64_si128(x, k, 0x11)), next);
}

__attribute__((target("pclmul,sse4.1"))) std::uint32_t update_clmul(std::uint32_t c, const std::uint8_t* data,
                                                                        std::size_t size) {
  // Callers pass at least 64 bytes.
  const auto load = [](const std::uint8_t* p) { return _mm_loadu_si128(reinterpret_cast<const __m128i*>(p)); };
  __m128i x0 = _mm_xor_si128(load(data), _mm_cvtsi32_si128(static_cast<int>(c)));
  __m128i x1 = load(data + 16), x2 = load(data + 32), x3 = load(data + 48);
  data += 64;
  size -= 64;
  const __m128i k4 = _mm_set_epi64x(static_cast<long long>(kFold4High), static_cast<long long>(kFold4Low));
  while (size >= 64) {
    x0 = fold(x0, k4, load(data));
    x1 = fold(x1, k4, load(data + 16));
    x2 = fold(x2, k4, load(data + 32));
    x3 = fold(x3, k4, load(data + 48));
    data += 64;
    size -= 64;
  }
  const __m128i k1 = _mm_set_epi64x(static_cast<long long>(kFold1High), static_cast<long long>(kFold1Low));
  __m128i x = fold(x0, k1, x1);
  x = fold(x, k1, x2);
  x = fold(x, k1, x3);
  while (size >= 16) {
    x = fold(x, k1, load(data));
    data += 16;
    size -= 16;
  }
  alignas(16) std::uint8_t folded[16];
  _mm_store_si128(reinterpret_cast<__m128i*>(folded), x);
  return update_tables(update_tables(0u, folded, sizeof folded), data, size);
}

bool cpu_has_clmul() {
  static const bool has = __builtin_cpu_supports("pclmul") && __builtin_cpu_supports("sse4.1");
  return has;
}
#endif

}  // namespace

void Crc32::update(const std::uint8_t* data, std::size_t size) {
#ifdef MAV_MCAP_CRC_CLMUL
  if (size >= 64 && cpu_has_clmul()) {
    state_ = update_clmul(state_, data, size);
    return;
  }
#endif
  state_ = update_tables(state_, data, size);
}

std::uint32_t crc32(const std::uint8_t* data, std::size_t size) {
  Crc32 c;
  c.update(data, size);
  return c.value();
}

}  // namespace mav::mcap
