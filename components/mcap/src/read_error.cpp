#include "mav_mcap/read_error.hpp"

namespace mav::mcap {

std::string to_string(ReadErrorKind kind) {
  switch (kind) {
    case ReadErrorKind::kBadMagic: return "bad_magic";
    case ReadErrorKind::kTruncated: return "truncated";
    case ReadErrorKind::kCrcMismatch: return "crc_mismatch";
    case ReadErrorKind::kMalformed: return "malformed";
    case ReadErrorKind::kUnsupported: return "unsupported";
  }
  return "unknown";
}

ReadError::ReadError(ReadErrorKind kind, std::uint64_t offset, std::string detail)
    : std::runtime_error("offset " + std::to_string(offset) + ": " + detail),
      kind_(kind),
      offset_(offset),
      detail_(std::move(detail)) {}

}  // namespace mav::mcap
