#pragma once
// Chunk compression (spec "Chunk", well-known compression formats): "zstd" is a Zstandard frame,
// "lz4" an LZ4 *frame* (not a raw block), "" no compression. The contexts are created once and
// reused for every chunk, so compressing a chunk allocates nothing once the output buffer has
// grown to its working size.
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

#include "mav_mcap/record_encoding.hpp"

namespace mav::mcap {

enum class Compression { kNone, kZstd, kLz4 };

/// The name the Chunk record stores: "", "zstd", "lz4".
std::string_view chunk_compression_name(Compression c);
/// The name options use: "none", "zstd", "lz4".
std::string_view option_name(Compression c);
/// Parses an options value ("none" | "zstd" | "lz4"); std::invalid_argument otherwise.
Compression parse_compression_option(std::string_view value);

class ChunkCompressor {
 public:
  /// `zstd_level`: 1 (fast) .. 19; ignored for other formats.
  ChunkCompressor(Compression c, int zstd_level);
  ~ChunkCompressor();
  ChunkCompressor(const ChunkCompressor&) = delete;
  ChunkCompressor& operator=(const ChunkCompressor&) = delete;

  Compression compression() const { return compression_; }
  /// Replaces `out` with the compressed form of `in` (kNone: a copy). Throws std::runtime_error
  /// if the library reports an error.
  void compress(ByteSpan in, Bytes& out);

 private:
  struct Impl;
  Compression compression_;
  int zstd_level_;
  std::unique_ptr<Impl> impl_;
};

class ChunkDecompressor {
 public:
  ChunkDecompressor();
  ~ChunkDecompressor();
  ChunkDecompressor(const ChunkDecompressor&) = delete;
  ChunkDecompressor& operator=(const ChunkDecompressor&) = delete;

  /// True for "", "zstd" and "lz4".
  static bool supports(std::string_view chunk_compression);
  /// Decompresses `in` (compressed with `chunk_compression`) into `out`, which must come out
  /// exactly `uncompressed_size` bytes. Throws DecodeError saying what went wrong.
  void decompress(std::string_view chunk_compression, ByteSpan in, std::uint64_t uncompressed_size, Bytes& out);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mav::mcap
