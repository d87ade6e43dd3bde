#pragma once
// What the reader reports about a damaged file: the byte offset where the problem is and what
// was expected there, e.g.
//   "offset 123456: Chunk record of 40000 bytes runs past the end of the file (31000 bytes left)"
//   "offset 0: expected MCAP magic 89 4D 43 41 50 30 0D 0A, found 7F 45 4C 46 02 01 01 00"
//   "offset 2110: Chunk CRC mismatch: uncompressed_crc says 0x1A2B3C4D, records give 0x99887766"
// Problems inside a chunk name the chunk's offset (the unit the reader skips or keeps).
#include <cstdint>
#include <stdexcept>
#include <string>

namespace mav::mcap {

enum class ReadErrorKind {
  kBadMagic,     ///< not an MCAP file (or its first bytes are damaged)
  kTruncated,    ///< the file ends inside a record, or without Footer/magic
  kCrcMismatch,  ///< a chunk, data-section or summary CRC does not match
  kMalformed,    ///< a record's fields do not fit its length, or break a rule of the spec
  kUnsupported,  ///< e.g. a chunk compression other than "", zstd, lz4
};

std::string to_string(ReadErrorKind kind);

class ReadError : public std::runtime_error {
 public:
  ReadError(ReadErrorKind kind, std::uint64_t offset, std::string detail);
  ReadErrorKind kind() const { return kind_; }
  /// File offset of the record (or byte) at fault.
  std::uint64_t offset() const { return offset_; }
  /// The message without the "offset N: " prefix.
  const std::string& detail() const { return detail_; }

 private:
  ReadErrorKind kind_;
  std::uint64_t offset_;
  std::string detail_;
};

}  // namespace mav::mcap
