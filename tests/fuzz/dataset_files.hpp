#pragma once
// For the dataset harnesses: one fuzz input as a folder of files. The input is split at the
// line "--8<--" into parts; part i becomes files[i] under a fresh scratch folder (a missing part
// leaves its file out, an empty part is an empty file), so one input describes a whole EuRoC or
// TUM folder and the mutations reach the checks across its files.
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "fuzz_support.hpp"

namespace mav::fuzz {

inline constexpr std::string_view kPartSeparator = "\n--8<--\n";

inline std::vector<std::string_view> split_parts(std::string_view text) {
  std::vector<std::string_view> parts;
  while (true) {
    const std::size_t at = text.find(kPartSeparator);
    if (at == std::string_view::npos) {
      parts.push_back(text);
      return parts;
    }
    parts.push_back(text.substr(0, at));
    text.remove_prefix(at + kPartSeparator.size());
  }
}

/// Recreates scratch folder `name` holding the parts of `text` as `files` (relative paths).
inline std::string write_folder(const std::string& name, std::string_view text, const std::vector<std::string>& files) {
  const std::filesystem::path root = scratch_dir() / name;
  std::filesystem::remove_all(root);
  std::filesystem::create_directories(root);
  const auto parts = split_parts(text);
  for (std::size_t i = 0; i < parts.size() && i < files.size(); ++i) {
    const std::filesystem::path rel = std::filesystem::path(name) / files[i];
    std::filesystem::create_directories(scratch_dir() / rel.parent_path());
    write_scratch_file(rel.string(), parts[i]);
  }
  return root.string();
}

}  // namespace mav::fuzz
