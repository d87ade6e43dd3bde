#pragma once
// MCAP reader (https://mcap.dev/spec) for recordings made by Writer or any other MCAP writer.
//
// open() reads the Footer and summary when the file has them (channels, schemas, statistics,
// chunk indexes without touching the data section). A file without a usable Footer (the
// recorder was killed, the disk filled) is read by a linear scan from the start instead.
//
// Damage never throws out of a cursor: it is recorded as a ReadError (byte offset + what was
// expected) and reading goes on where the record framing allows: a chunk whose CRC fails or
// that does not decompress is skipped whole (its messages are not delivered, the next chunk
// is read), a cut ends the scan after the last complete chunk. So a cursor always delivers
// exactly the messages of the intact chunks before the bad spot, plus the error ("recover").
// ReadReport::throw_if_error() turns that into a strict mode.
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "mav_mcap/read_error.hpp"
#include "mav_mcap/records.hpp"

namespace mav::mcap {

struct ReaderOptions {
  /// Check chunk uncompressed_crc, DataEnd data_section_crc and Footer summary_crc when non-zero.
  bool verify_crcs = true;
  /// A chunk or record larger than this is reported (kMalformed) instead of allocated: a damaged
  /// length field must not ask for 2^60 bytes. Default 1 GiB.
  std::uint64_t max_record_bytes = 1ull << 30;
};

enum class ReadOrder {
  kFile,     ///< as stored (a linear scan; works on every file, truncated ones included)
  kLogTime,  ///< by log_time across chunks (ties: chunk order, then file order)
};

/// One message; the pointers and `data` stay valid until the cursor's next call to next().
struct MessageView {
  const Channel* channel = nullptr;
  const Schema* schema = nullptr;  ///< nullptr when the channel has no schema (schema_id 0)
  std::uint32_t sequence = 0;
  std::uint64_t log_time_ns = 0;
  std::uint64_t publish_time_ns = 0;
  std::span<const std::uint8_t> data;
  /// File offset of the Chunk record that holds the message (of the Message record itself for a
  /// message outside chunks).
  std::uint64_t chunk_offset = 0;
};

struct ReaderState;  // internal

/// Pulls messages one at a time. The Reader must outlive its cursors and not be reopened while
/// they are in use.
class MessageCursor {
 public:
  ~MessageCursor();
  MessageCursor(MessageCursor&&) noexcept;
  MessageCursor& operator=(MessageCursor&&) noexcept;

  /// The next message, or nullptr when there are no more (end of file or the damage ends it).
  const MessageView* next();
  /// Problems met so far, in the order found.
  const std::vector<ReadError>& issues() const;
  /// Complete chunks decoded so far (those skipped for damage not counted).
  std::uint64_t chunks_read() const;
  /// Chunks decoded so far per compression ("none", "zstd", "lz4").
  const std::map<std::string, std::uint64_t>& chunks_by_compression() const;

  struct Impl;

 private:
  friend class Reader;
  explicit MessageCursor(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

struct ReadReport {
  std::uint64_t messages = 0;
  std::vector<ReadError> issues;  ///< empty: every record read and every CRC checked out
  bool ok() const { return issues.empty(); }
  /// Throws the first issue (a ReadError) if there is one.
  void throw_if_error() const;
};

struct ChannelInfo {
  std::uint16_t id = 0;
  std::string topic;
  std::string message_encoding;
  std::string schema_name;      ///< "" when the channel has no schema
  std::string schema_encoding;
  std::uint64_t message_count = 0;
};

/// What `ros2 bag info` shows.
struct FileInfo {
  std::string path;
  std::uint64_t file_size_bytes = 0;
  std::string profile;
  std::string library;
  bool from_summary = false;  ///< counts come from the summary (else from a full scan)
  std::uint64_t message_count = 0;
  std::uint64_t start_time_ns = 0;  ///< earliest log_time (0 without messages)
  std::uint64_t end_time_ns = 0;
  std::uint64_t duration_ns = 0;
  std::uint64_t chunk_count = 0;
  std::map<std::string, std::uint64_t> chunks_by_compression;  ///< "none" | "zstd" | "lz4" -> count
  std::vector<ChannelInfo> channels;                            ///< by channel id
  std::vector<ReadError> issues;                                ///< what open() and the scan found
};

/// ros2-bag-info-like text: size, duration, start/end, message and chunk counts, one line per topic.
std::string format_info(const FileInfo& info);

class Reader {
 public:
  explicit Reader(ReaderOptions options = {});
  ~Reader();
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  /// Opens `path`. Throws std::system_error (cannot open / read, naming the file) or ReadError
  /// (kBadMagic / kTruncated at offset 0: not an MCAP file). Everything else is recoverable and
  /// lands in open_issues() (e.g. no Footer: a truncated file, read by linear scan).
  void open(const std::string& path);
  void close();
  const std::string& path() const;
  std::uint64_t file_size() const;

  const Header& header() const;
  /// True when a valid Footer points at a summary whose CRC (if any) checks out.
  bool has_summary() const;
  const std::vector<ReadError>& open_issues() const;
  /// From the summary at open(); a linear cursor adds the ones it meets in the data section.
  const std::map<std::uint16_t, Schema>& schemas() const;
  const std::map<std::uint16_t, Channel>& channels() const;
  const std::optional<Statistics>& statistics() const;
  const std::vector<ChunkIndex>& chunk_indexes() const;

  /// A cursor over all messages. kLogTime uses the chunk indexes when there is a summary and a
  /// quick header-only scan of the chunks otherwise.
  MessageCursor messages(ReadOrder order = ReadOrder::kFile) const;
  /// Calls `fn` for every message (recover mode: damage is reported, not thrown).
  ReadReport read_all(const std::function<void(const MessageView&)>& fn, ReadOrder order = ReadOrder::kFile) const;
  /// Topics, schema names, counts, times, chunks; from the summary when there is one, else from
  /// a full scan.
  FileInfo info() const;

 private:
  std::unique_ptr<ReaderState> state_;
};

}  // namespace mav::mcap
