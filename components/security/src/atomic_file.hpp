#pragma once
// Files replaced whole: written to a temporary name beside the target, flushed, given their mode
// and renamed over it, so a reader (a component starting) never sees half a key or document.
#include <filesystem>
#include <string>
#include <sys/types.h>

namespace mav::security::detail {

/// Throws std::runtime_error naming the file and the system error.
void write_file_atomically(const std::filesystem::path& file, const std::string& content, mode_t mode);

/// Reads the whole file; false with `error` set when it cannot be opened.
bool read_text_file(const std::filesystem::path& file, std::string& content, std::string& error);

}  // namespace mav::security::detail
