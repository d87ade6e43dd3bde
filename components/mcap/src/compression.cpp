#include "mav_mcap/compression.hpp"

#include <lz4frame.h>
#include <zstd.h>

#include <cstring>
#include <stdexcept>

namespace mav::mcap {

std::string_view chunk_compression_name(Compression c) {
  switch (c) {
    case Compression::kNone: return "";
    case Compression::kZstd: return "zstd";
    case Compression::kLz4: return "lz4";
  }
  return "";
}

std::string_view option_name(Compression c) {
  switch (c) {
    case Compression::kNone: return "none";
    case Compression::kZstd: return "zstd";
    case Compression::kLz4: return "lz4";
  }
  return "none";
}

Compression parse_compression_option(std::string_view value) {
  if (value == "none") return Compression::kNone;
  if (value == "zstd") return Compression::kZstd;
  if (value == "lz4") return Compression::kLz4;
  throw std::invalid_argument("mcap: compression '" + std::string(value) + "' is not one of none, zstd, lz4");
}

// --- compressor ---------------------------------------------------------------------------------

struct ChunkCompressor::Impl {
  ZSTD_CCtx* zstd = nullptr;
  LZ4F_cctx* lz4 = nullptr;
  ~Impl() {
    if (zstd) ZSTD_freeCCtx(zstd);
    if (lz4) LZ4F_freeCompressionContext(lz4);
  }
};

ChunkCompressor::ChunkCompressor(Compression c, int zstd_level)
    : compression_(c), zstd_level_(zstd_level), impl_(std::make_unique<Impl>()) {
  if (c == Compression::kZstd) {
    impl_->zstd = ZSTD_createCCtx();
    if (!impl_->zstd) throw std::runtime_error("mcap: ZSTD_createCCtx failed (out of memory)");
  } else if (c == Compression::kLz4) {
    const LZ4F_errorCode_t e = LZ4F_createCompressionContext(&impl_->lz4, LZ4F_VERSION);
    if (LZ4F_isError(e))
      throw std::runtime_error(std::string("mcap: LZ4F_createCompressionContext failed: ") + LZ4F_getErrorName(e));
  }
}

ChunkCompressor::~ChunkCompressor() = default;

void ChunkCompressor::compress(ByteSpan in, Bytes& out) {
  switch (compression_) {
    case Compression::kNone:
      out.assign(in.begin(), in.end());
      return;
    case Compression::kZstd: {
      out.resize(ZSTD_compressBound(in.size()));
      const std::size_t n = ZSTD_compressCCtx(impl_->zstd, out.data(), out.size(), in.data(), in.size(), zstd_level_);
      if (ZSTD_isError(n)) throw std::runtime_error(std::string("mcap: zstd compression failed: ") + ZSTD_getErrorName(n));
      out.resize(n);
      return;
    }
    case Compression::kLz4: {
      LZ4F_preferences_t prefs;
      std::memset(&prefs, 0, sizeof(prefs));
      prefs.frameInfo.contentSize = in.size();  // lets a reader check the size up front
      const std::size_t bound = LZ4F_HEADER_SIZE_MAX + LZ4F_compressBound(in.size(), &prefs);
      out.resize(bound);
      auto check = [](std::size_t r, const char* step) {
        if (LZ4F_isError(r)) throw std::runtime_error(std::string("mcap: lz4 ") + step + " failed: " + LZ4F_getErrorName(r));
        return r;
      };
      std::size_t pos = check(LZ4F_compressBegin(impl_->lz4, out.data(), out.size(), &prefs), "compressBegin");
      pos += check(LZ4F_compressUpdate(impl_->lz4, out.data() + pos, out.size() - pos, in.data(), in.size(), nullptr),
                   "compressUpdate");
      pos += check(LZ4F_compressEnd(impl_->lz4, out.data() + pos, out.size() - pos, nullptr), "compressEnd");
      out.resize(pos);
      return;
    }
  }
}

// --- decompressor -------------------------------------------------------------------------------

struct ChunkDecompressor::Impl {
  ZSTD_DCtx* zstd = nullptr;
  LZ4F_dctx* lz4 = nullptr;
  ~Impl() {
    if (zstd) ZSTD_freeDCtx(zstd);
    if (lz4) LZ4F_freeDecompressionContext(lz4);
  }
};

ChunkDecompressor::ChunkDecompressor() : impl_(std::make_unique<Impl>()) {}
ChunkDecompressor::~ChunkDecompressor() = default;

bool ChunkDecompressor::supports(std::string_view c) { return c.empty() || c == "zstd" || c == "lz4"; }

void ChunkDecompressor::decompress(std::string_view c, ByteSpan in, std::uint64_t uncompressed_size, Bytes& out) {
  out.resize(static_cast<std::size_t>(uncompressed_size));
  if (c.empty()) {
    if (in.size() != uncompressed_size)
      throw DecodeError("uncompressed chunk holds " + std::to_string(in.size()) + " bytes, its uncompressed_size says " +
                        std::to_string(uncompressed_size));
    if (!in.empty()) std::memcpy(out.data(), in.data(), in.size());
    return;
  }
  if (c == "zstd") {
    if (!impl_->zstd) impl_->zstd = ZSTD_createDCtx();
    if (!impl_->zstd) throw DecodeError("ZSTD_createDCtx failed (out of memory)");
    const std::size_t n = ZSTD_decompressDCtx(impl_->zstd, out.data(), out.size(), in.data(), in.size());
    if (ZSTD_isError(n)) throw DecodeError(std::string("zstd decompression failed: ") + ZSTD_getErrorName(n));
    if (n != uncompressed_size)
      throw DecodeError("zstd data decompressed to " + std::to_string(n) + " bytes, uncompressed_size says " +
                        std::to_string(uncompressed_size));
    return;
  }
  if (c == "lz4") {
    if (!impl_->lz4) {
      const LZ4F_errorCode_t e = LZ4F_createDecompressionContext(&impl_->lz4, LZ4F_VERSION);
      if (LZ4F_isError(e)) throw DecodeError(std::string("LZ4F_createDecompressionContext failed: ") + LZ4F_getErrorName(e));
    }
    LZ4F_resetDecompressionContext(impl_->lz4);
    std::size_t in_pos = 0, out_pos = 0;
    while (true) {
      std::size_t src_size = in.size() - in_pos;
      std::size_t dst_size = out.size() - out_pos;
      const std::size_t hint =
          LZ4F_decompress(impl_->lz4, out.data() + out_pos, &dst_size, in.data() + in_pos, &src_size, nullptr);
      if (LZ4F_isError(hint)) {
        LZ4F_resetDecompressionContext(impl_->lz4);
        throw DecodeError(std::string("lz4 frame decompression failed: ") + LZ4F_getErrorName(hint));
      }
      in_pos += src_size;
      out_pos += dst_size;
      if (hint == 0) break;  // end of frame
      if (src_size == 0 && dst_size == 0) {
        // No progress: the input ended inside the frame or the output is full.
        throw DecodeError(in_pos >= in.size() ? "lz4 frame ends early (truncated chunk data)"
                                              : "lz4 frame decompresses to more than uncompressed_size = " +
                                                    std::to_string(uncompressed_size) + " bytes");
      }
    }
    if (out_pos != uncompressed_size)
      throw DecodeError("lz4 data decompressed to " + std::to_string(out_pos) + " bytes, uncompressed_size says " +
                        std::to_string(uncompressed_size));
    return;
  }
  throw DecodeError("unsupported chunk compression '" + std::string(c) + "' (supported: \"\", zstd, lz4)");
}

}  // namespace mav::mcap
