#pragma once
// Reading a credential or document whole. (Writing goes through mav_files: a temporary beside
// the target, then a rename, so a component starting never sees half a key or document.)
#include <filesystem>
#include <string>

namespace mav::security::detail {

/// Reads the whole file; false with `error` set when it cannot be opened.
bool read_text_file(const std::filesystem::path& file, std::string& content, std::string& error);

}  // namespace mav::security::detail
