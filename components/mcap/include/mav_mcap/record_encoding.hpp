#pragma once
// Byte-level encoding and decoding of MCAP records (spec "Serialization"): little-endian
// fixed-width integers, uint32-length-prefixed strings, maps and arrays.
//
// Encoding appends to a caller-owned std::vector so the writer's chunk buffer is reused across
// chunks (its capacity survives clear()); the only per-message work is one resize and a memcpy.
// Decoding checks every length against the bytes actually present and throws DecodeError naming
// the record and field; callers add the file offset (ReadError) since only they know it.
#include <cstddef>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "mav_mcap/records.hpp"

namespace mav::mcap {

using Bytes = std::vector<std::uint8_t>;
using ByteSpan = std::span<const std::uint8_t>;

/// A malformed record: "<Record> record: field '<name>' needs N bytes, M left".
class DecodeError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// (log_time_ns, offset of the Message record from the start of the uncompressed chunk records).
struct MessageIndexEntry {
  std::uint64_t log_time_ns = 0;
  std::uint64_t offset = 0;
};

// --- little-endian primitives -------------------------------------------------------------------
inline void store_le16(std::uint8_t* p, std::uint16_t v) {
  p[0] = static_cast<std::uint8_t>(v);
  p[1] = static_cast<std::uint8_t>(v >> 8);
}
inline void store_le32(std::uint8_t* p, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}
inline void store_le64(std::uint8_t* p, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}
inline std::uint16_t load_le16(const std::uint8_t* p) {
  return static_cast<std::uint16_t>(p[0] | (p[1] << 8));
}
inline std::uint32_t load_le32(const std::uint8_t* p) {
  std::uint32_t v = 0;
  for (int i = 3; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}
inline std::uint64_t load_le64(const std::uint8_t* p) {
  std::uint64_t v = 0;
  for (int i = 7; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}

/// Appends fields to a buffer; begin_record()/end_record() frame a record and fill its length.
class RecordBuilder {
 public:
  explicit RecordBuilder(Bytes& out) : out_(out) {}
  void u8(std::uint8_t v) { out_.push_back(v); }
  void u16(std::uint16_t v) { store_le16(grow(2), v); }
  void u32(std::uint32_t v) { store_le32(grow(4), v); }
  void u64(std::uint64_t v) { store_le64(grow(8), v); }
  /// uint32 length + bytes; throws std::length_error above 4 GiB.
  void string(std::string_view s);
  void raw(const std::uint8_t* data, std::size_t size);
  /// Writes the opcode and a placeholder length; returns the offset of the content.
  std::size_t begin_record(Opcode op);
  /// Fills the length of the record whose content starts at `content_start`.
  void end_record(std::size_t content_start);

 private:
  std::uint8_t* grow(std::size_t n) {
    const std::size_t at = out_.size();
    out_.resize(at + n);
    return out_.data() + at;
  }
  Bytes& out_;
};

// --- whole records (each returns the number of bytes appended) ----------------------------------
std::size_t append_header(Bytes& out, const Header& h);
std::size_t append_footer(Bytes& out, const Footer& f);
std::size_t append_schema(Bytes& out, const Schema& s);
std::size_t append_channel(Bytes& out, const Channel& c);
std::size_t append_message(Bytes& out, const MessageHeader& m, const std::uint8_t* data, std::size_t size);
/// The Chunk record up to (not including) the compressed records; h.records_size must be set.
std::size_t append_chunk_prefix(Bytes& out, const ChunkHeader& h);
std::size_t append_message_index(Bytes& out, std::uint16_t channel_id, std::span<const MessageIndexEntry> entries);
std::size_t append_chunk_index(Bytes& out, const ChunkIndex& c);
std::size_t append_statistics(Bytes& out, const Statistics& s);
std::size_t append_summary_offset(Bytes& out, const SummaryOffset& s);
std::size_t append_data_end(Bytes& out, const DataEnd& d);

/// Reads fields from a record's content, bounds-checked; errors name `record` and the field.
class FieldReader {
 public:
  FieldReader(ByteSpan content, const char* record) : data_(content), record_(record) {}
  std::uint8_t u8(const char* field);
  std::uint16_t u16(const char* field);
  std::uint32_t u32(const char* field);
  std::uint64_t u64(const char* field);
  std::string string(const char* field);
  /// `n` raw bytes.
  ByteSpan bytes(std::uint64_t n, const char* field);
  /// A uint32 byte-length prefix followed by that many bytes (Map / Array / Schema data).
  ByteSpan prefixed_u32(const char* field);
  ByteSpan rest() const { return data_.subspan(pos_); }
  std::size_t remaining() const { return data_.size() - pos_; }
  std::size_t position() const { return pos_; }

 private:
  void need(std::uint64_t n, const char* field) const;
  ByteSpan data_;
  std::size_t pos_ = 0;
  const char* record_;
};

Header decode_header(ByteSpan content);
Footer decode_footer(ByteSpan content);
Schema decode_schema(ByteSpan content);
Channel decode_channel(ByteSpan content);
/// The fixed fields; the data is content.subspan(kMessageFixedBytes).
MessageHeader decode_message_header(ByteSpan content);
/// The fields before the records; `records_offset` receives where the records start in content.
ChunkHeader decode_chunk_header(ByteSpan content, std::size_t* records_offset);
std::pair<std::uint16_t, std::vector<MessageIndexEntry>> decode_message_index(ByteSpan content);
ChunkIndex decode_chunk_index(ByteSpan content);
Statistics decode_statistics(ByteSpan content);
SummaryOffset decode_summary_offset(ByteSpan content);
DataEnd decode_data_end(ByteSpan content);

}  // namespace mav::mcap
