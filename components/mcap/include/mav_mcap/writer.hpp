#pragma once
// MCAP writer (https://mcap.dev/spec): streams one recording to a file.
//
//   <magic><Header>
//   <Chunk: [Schema][Channel] Message Message ...><MessageIndex per channel> ...  (data section)
//   <DataEnd>
//   <Schema...><Channel...><Statistics><ChunkIndex...>                          (summary)
//   <SummaryOffset per group><Footer><magic>
//
// A Schema and Channel record goes into the chunk that holds the first message on the channel
// (as the official writers do), so every chunk prefix of the file is self-describing. Each
// finished chunk is written with write(2) at once: a file cut anywhere (SIGKILL, full disk)
// stays readable up to its last complete chunk by a linear scan (Reader does this).
//
// Cost: write_message() copies the data into the reusable chunk buffer and appends one index
// entry; a chunk costs one CRC-32 pass, one compression call (contexts reused) and three
// write(2) calls. Not thread-safe: one thread (the recorder's) owns a Writer.
#include <cstdint>
#include <map>
#include <memory>
#include <span>
#include <string>
#include <string_view>

#include "mav_mcap/writer_options.hpp"

namespace mav::mcap {

struct WriterStats {
  std::uint64_t message_count = 0;
  std::uint64_t chunk_count = 0;
  std::uint64_t uncompressed_bytes = 0;  ///< message + schema/channel records put into chunks
  std::uint64_t file_bytes = 0;          ///< bytes written to the file so far
};

class Writer {
 public:
  /// Validates the options (std::invalid_argument).
  explicit Writer(WriterOptions options = {});
  /// Closes an open file, swallowing errors: call close() to see them.
  ~Writer();
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  /// Creates/truncates `path` and writes the magic and Header. Forgets schemas and channels of
  /// a previous file. std::system_error on I/O failure; std::logic_error if a file is open.
  void open(const std::string& path);
  bool is_open() const;

  /// Registers a schema and returns its id (1, 2, ...). `encoding`: "ros2msg", "ros2idl", ...
  std::uint16_t add_schema(std::string_view name, std::string_view encoding, std::span<const std::uint8_t> data);
  std::uint16_t add_schema(std::string_view name, std::string_view encoding, std::string_view text);
  /// Registers a channel and returns its id (1, 2, ...). schema_id 0 means "no schema";
  /// any other id must come from add_schema (std::invalid_argument otherwise).
  std::uint16_t add_channel(std::uint16_t schema_id, std::string_view topic, std::string_view message_encoding = "cdr",
                            const std::map<std::string, std::string>& metadata = {});

  /// Appends one message (data stored byte for byte). Times in nanoseconds. Throws
  /// std::invalid_argument for an unknown channel, std::system_error when a chunk write fails
  /// (after which the writer refuses further calls: the file ends at its last good chunk).
  void write_message(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time_ns,
                     std::uint64_t publish_time_ns, std::span<const std::uint8_t> data);

  /// Closes the current chunk now even if it is not full (e.g. from a 1 s timer so a quiet
  /// recording still reaches the disk). No-op when the chunk is empty.
  void flush_chunk();

  /// Writes the last chunk, DataEnd, summary, summary offsets, Footer and magic, and closes the
  /// file. No-op if not open.
  void close();

  const WriterStats& stats() const;
  const WriterOptions& options() const;
  const std::string& path() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mav::mcap
