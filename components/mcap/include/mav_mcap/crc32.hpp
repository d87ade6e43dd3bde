#pragma once
// CRC-32 as MCAP uses it (spec "Chunk", "Data End", "Footer"): the zlib / IEEE 802.3 CRC,
// reflected polynomial 0xEDB88320, initial value and final XOR 0xFFFFFFFF. crc32("123456789")
// is 0xCBF43926.
//
// Incremental use: `Crc32 c; c.update(a); c.update(b); c.value()` equals crc32(a + b). Slicing-by-8
// tables make it about 8 bytes per step, so CRC-ing a 300 kB image costs well under a
// millisecond (the writer CRCs every chunk and the whole data section).
#include <cstddef>
#include <cstdint>
#include <span>

namespace mav::mcap {

class Crc32 {
 public:
  void update(const std::uint8_t* data, std::size_t size);
  void update(std::span<const std::uint8_t> data) { update(data.data(), data.size()); }
  /// The CRC of everything passed to update() so far (the running state is not changed).
  std::uint32_t value() const { return state_ ^ 0xFFFFFFFFu; }
  void reset() { state_ = 0xFFFFFFFFu; }

 private:
  std::uint32_t state_ = 0xFFFFFFFFu;
};

/// One-shot CRC-32 of a byte range.
std::uint32_t crc32(const std::uint8_t* data, std::size_t size);
inline std::uint32_t crc32(std::span<const std::uint8_t> data) { return crc32(data.data(), data.size()); }

}  // namespace mav::mcap
