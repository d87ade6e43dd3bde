#pragma once
// Options of the MCAP writer (Ceres style: defaults here, validate() names the key and range).
#include <cstdint>
#include <string>

#include "mav_config/config.hpp"

namespace mav::mcap {

/// "mav <project version>", the Header's library field.
std::string default_library_name();

struct WriterOptions {
  /// A chunk is closed (compressed, written and handed to the OS) once its uncompressed records
  /// reach this many bytes; a single larger message gets a chunk of its own. 1 MiB keeps ~3
  /// camera frames per chunk: a SIGKILL loses at most the last ~0.25 s of a 15 Hz recording.
  /// Range [1, 1 GiB].
  std::uint64_t chunk_size_bytes = 1u << 20;
  /// "zstd" | "lz4" | "none". lz4 is the LZ4 frame format, as the spec requires.
  std::string compression = "zstd";
  /// Zstandard level, [1, 19]; 1 is the fastest and keeps a 15 Hz VGA recording at ~1 % of a core.
  int zstd_level = 1;
  /// Header profile; "ros2" tells readers the channels carry CDR-encoded ROS 2 style messages.
  std::string profile = "ros2";
  /// Header library string.
  std::string library = default_library_name();
  /// Fill the chunks' uncompressed_crc (one CRC-32 pass over each chunk's records).
  bool chunk_crc = true;
  /// Fill DataEnd's data_section_crc (one CRC-32 pass over every byte of the data section).
  bool data_section_crc = true;

  /// Throws std::invalid_argument "mcap::WriterOptions: key '<key>': expected <range>, got <v>".
  void validate() const;
  /// Reads the keys above from a YAML mapping (absent keys keep their defaults), then validates.
  static WriterOptions from_config(const config::Node& node);
};

}  // namespace mav::mcap
