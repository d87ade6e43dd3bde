#pragma once
// Internal: what a Reader knows about its file, shared with its cursors, and the pieces both
// cursors use (reading a record prefix, decoding a whole chunk).
#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "mav_mcap/compression.hpp"
#include "mav_mcap/read_error.hpp"
#include "mav_mcap/reader.hpp"
#include "mav_mcap/record_encoding.hpp"
#include "posix_file.hpp"

namespace mav::mcap {

struct ReaderState {
  ReaderOptions options;
  detail::InputFile file;
  Header header;
  std::optional<Footer> footer;
  std::uint64_t footer_offset = 0;  // valid when footer is set
  bool has_summary = false;
  std::map<std::uint16_t, Schema> schemas;
  std::map<std::uint16_t, Channel> channels;
  std::optional<Statistics> statistics;
  std::vector<ChunkIndex> chunk_indexes;
  std::vector<ReadError> open_issues;

  // First definition wins; the spec requires repeats to be identical.
  void add_schema(Schema s) {
    if (s.id != 0) schemas.try_emplace(s.id, std::move(s));
  }
  void add_channel(Channel c) { channels.try_emplace(c.id, std::move(c)); }
};

namespace detail {

struct RecordPrefix {
  std::uint8_t opcode = 0;
  std::uint64_t offset = 0;          // of the opcode byte
  std::uint64_t content_length = 0;  // bytes after the 9-byte prefix
  std::uint64_t end() const { return offset + kRecordPrefixBytes + content_length; }
};

/// Reads the prefix of the record at `offset` and checks that the whole record lies in the file
/// and under options.max_record_bytes; throws ReadError (kTruncated / kMalformed) otherwise.
RecordPrefix read_record_prefix(const ReaderState& st, std::uint64_t offset);

/// A decoded chunk: its decompressed records and where its messages are in them.
struct DecodedChunk {
  struct Entry {
    MessageHeader header;
    std::size_t data_offset = 0;  // in records
    std::size_t data_size = 0;
  };
  std::uint64_t file_offset = 0;
  ChunkHeader header;
  Bytes records;
  std::vector<Entry> messages;  // file order
  void clear() {
    records.clear();
    messages.clear();
  }
};

/// Decodes the Chunk record at `file_offset` whose content is `content`: header, decompression,
/// CRC, inner records (Schema/Channel are registered in `st`). Throws ReadError naming the
/// chunk's offset; on error `out` is left empty.
void decode_chunk(ReaderState& st, std::uint64_t file_offset, ByteSpan content, ChunkDecompressor& decompressor,
                  DecodedChunk& out);

/// "none" for "", else the name.
std::string compression_label(const std::string& chunk_compression);

/// Fills `view` for entry `e` of a chunk (or a loose message). Returns false, adding one issue
/// per unknown channel to `issues`, when the message's channel is unknown.
bool resolve_view(const ReaderState& st, const MessageHeader& h, ByteSpan data, std::uint64_t chunk_offset,
                  MessageView& view, std::set<std::uint16_t>& reported_channels, std::vector<ReadError>& issues);

}  // namespace detail

struct MessageCursor::Impl {
  virtual ~Impl() = default;
  virtual const MessageView* next() = 0;
  std::vector<ReadError> issues;
  std::uint64_t chunks_read = 0;
  std::map<std::string, std::uint64_t> chunks_by_compression;
};

namespace detail {
std::unique_ptr<MessageCursor::Impl> make_linear_cursor(ReaderState& st);
std::unique_ptr<MessageCursor::Impl> make_log_time_cursor(ReaderState& st);
}  // namespace detail

}  // namespace mav::mcap
