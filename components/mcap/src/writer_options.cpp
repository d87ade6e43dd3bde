#include "mav_mcap/writer_options.hpp"

#include <stdexcept>

#ifndef MAV_MCAP_PROJECT_VERSION
#define MAV_MCAP_PROJECT_VERSION "unknown"
#endif

namespace mav::mcap {

namespace {
constexpr std::uint64_t kMaxChunkSizeBytes = 1ull << 30;

[[noreturn]] void bad(const char* key, const std::string& expected, const std::string& got) {
  throw std::invalid_argument(std::string("mcap::WriterOptions: key '") + key + "': expected " + expected + ", got " + got);
}
}  // namespace

std::string default_library_name() { return std::string("mav ") + MAV_MCAP_PROJECT_VERSION; }

void WriterOptions::validate() const {
  if (chunk_size_bytes < 1 || chunk_size_bytes > kMaxChunkSizeBytes)
    bad("chunk_size_bytes", "an integer in [1, " + std::to_string(kMaxChunkSizeBytes) + "]", std::to_string(chunk_size_bytes));
  if (compression != "zstd" && compression != "lz4" && compression != "none")
    bad("compression", "one of zstd, lz4, none", "'" + compression + "'");
  if (zstd_level < 1 || zstd_level > 19) bad("zstd_level", "an integer in [1, 19]", std::to_string(zstd_level));
}

WriterOptions WriterOptions::from_config(const config::Node& node) {
  WriterOptions o;
  if (node.is_null()) return o;
  node.reject_unknown_keys(
      {"chunk_size_bytes", "compression", "zstd_level", "profile", "library", "chunk_crc", "data_section_crc"});
  o.chunk_size_bytes = static_cast<std::uint64_t>(node.get_int(
      "chunk_size_bytes", static_cast<std::int64_t>(o.chunk_size_bytes), {1.0, static_cast<double>(kMaxChunkSizeBytes)}));
  o.compression = node.get_enum("compression", o.compression, {"zstd", "lz4", "none"});
  o.zstd_level = static_cast<int>(node.get_int("zstd_level", o.zstd_level, {1.0, 19.0}));
  o.profile = node.get_string("profile", o.profile);
  o.library = node.get_string("library", o.library);
  o.chunk_crc = node.get_bool("chunk_crc", o.chunk_crc);
  o.data_section_crc = node.get_bool("data_section_crc", o.data_section_crc);
  o.validate();
  return o;
}

}  // namespace mav::mcap
