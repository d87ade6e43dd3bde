#pragma once
// Base64 (RFC 4648, standard alphabet, '=' padding): how Foxglove's `json` encoding carries the
// `bytes` fields of its schemas (image data, point-cloud data).
#include <cstdint>
#include <span>
#include <string>

namespace mav::viewer {

/// Appends the base64 text of `bytes` to `out` (4 characters per 3 bytes, padded).
void append_base64(std::span<const std::uint8_t> bytes, std::string& out);
std::string base64(std::span<const std::uint8_t> bytes);

}  // namespace mav::viewer
