#pragma once
// The MCAP records this library writes and reads, field for field as the MCAP format
// specification (https://mcap.dev/spec, major version 0) lays them out. Timestamps are uint64
// nanoseconds (the ros2 profile: nanoseconds since the Unix epoch, or sim time).
//
// Every record on disk is <opcode uint8><content length uint64><content>, little-endian;
// String = uint32 byte length + UTF-8, Map/Array = uint32 byte length + entries.
#include <array>
#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace mav::mcap {

/// 0x89 'M' 'C' 'A' 'P' '0' '\r' '\n': first and last 8 bytes of every file ('0' is the major
/// version).
inline constexpr std::array<std::uint8_t, 8> kMagic = {0x89, 'M', 'C', 'A', 'P', 0x30, '\r', '\n'};

/// Record opcodes (spec "Records"). 0x80-0xFF are for applications; readers skip what they do not
/// know.
enum class Opcode : std::uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kAttachment = 0x09,
  kAttachmentIndex = 0x0A,
  kStatistics = 0x0B,
  kMetadata = 0x0C,
  kMetadataIndex = 0x0D,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};

/// "Chunk", "Message", ... for messages; "opcode 0x42" for unknown values.
std::string opcode_name(std::uint8_t opcode);

/// opcode (1) + content length (8).
inline constexpr std::size_t kRecordPrefixBytes = 9;
/// Footer content: summary_start, summary_offset_start, summary_crc.
inline constexpr std::uint64_t kFooterContentBytes = 8 + 8 + 4;
/// The whole Footer record; the footer starts this many bytes + 8 (magic) before the end.
inline constexpr std::uint64_t kFooterRecordBytes = kRecordPrefixBytes + kFooterContentBytes;
/// Message content before its data: channel_id, sequence, log_time, publish_time.
inline constexpr std::uint64_t kMessageFixedBytes = 2 + 4 + 8 + 8;

struct Header {
  std::string profile;  ///< "ros2" for our files
  std::string library;  ///< writer name and version, e.g. "mav 0.1.0"
};

struct Footer {
  std::uint64_t summary_start = 0;         ///< file offset of the first summary record, 0 = none
  std::uint64_t summary_offset_start = 0;  ///< file offset of the first Summary Offset, 0 = none
  std::uint32_t summary_crc = 0;           ///< CRC-32 of [summary_start, summary_crc field), 0 = none
};

struct Schema {
  std::uint16_t id = 0;          ///< 1..65535 (0 means "no schema" and is invalid as a record)
  std::string name;              ///< e.g. "mav_msgs/msg/Image"
  std::string encoding;          ///< "ros2msg", "ros2idl", ...
  std::vector<std::uint8_t> data;  ///< the schema text, exactly as given
  bool operator==(const Schema&) const = default;
};

struct Channel {
  std::uint16_t id = 0;
  std::uint16_t schema_id = 0;  ///< 0: no schema
  std::string topic;
  std::string message_encoding;  ///< "cdr" for DDS samples
  std::map<std::string, std::string> metadata;
  bool operator==(const Channel&) const = default;
};

/// The fixed fields of a Message record; the data bytes follow them to the end of the record.
struct MessageHeader {
  std::uint16_t channel_id = 0;
  std::uint32_t sequence = 0;
  std::uint64_t log_time_ns = 0;
  std::uint64_t publish_time_ns = 0;
};

/// The fields of a Chunk record before its (compressed) records.
struct ChunkHeader {
  std::uint64_t message_start_time_ns = 0;
  std::uint64_t message_end_time_ns = 0;
  std::uint64_t uncompressed_size = 0;
  std::uint32_t uncompressed_crc = 0;  ///< 0: not computed
  std::string compression;             ///< "" (none), "zstd" or "lz4"
  std::uint64_t records_size = 0;      ///< bytes of the compressed records field
};

struct ChunkIndex {
  std::uint64_t message_start_time_ns = 0;
  std::uint64_t message_end_time_ns = 0;
  std::uint64_t chunk_start_offset = 0;  ///< file offset of the Chunk record's opcode
  std::uint64_t chunk_length = 0;        ///< the whole Chunk record, prefix included
  std::map<std::uint16_t, std::uint64_t> message_index_offsets;  ///< channel id -> file offset
  std::uint64_t message_index_length = 0;  ///< all Message Index records after the chunk
  std::string compression;
  std::uint64_t compressed_size = 0;
  std::uint64_t uncompressed_size = 0;
};

struct Statistics {
  std::uint64_t message_count = 0;
  std::uint16_t schema_count = 0;
  std::uint32_t channel_count = 0;
  std::uint32_t attachment_count = 0;
  std::uint32_t metadata_count = 0;
  std::uint32_t chunk_count = 0;
  std::uint64_t message_start_time_ns = 0;
  std::uint64_t message_end_time_ns = 0;
  std::map<std::uint16_t, std::uint64_t> channel_message_counts;
};

struct SummaryOffset {
  std::uint8_t group_opcode = 0;
  std::uint64_t group_start = 0;
  std::uint64_t group_length = 0;
};

struct DataEnd {
  std::uint32_t data_section_crc = 0;  ///< CRC-32 of bytes [0, DataEnd record), 0 = none
};

}  // namespace mav::mcap
