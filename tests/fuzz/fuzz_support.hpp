#pragma once
// Shared helpers of the fuzz harnesses (issue 9, "Bad input"): where the source tree is, a
// scratch file for readers that take a path, and a byte-stream splitter.
//
// Every harness is `extern "C" int LLVMFuzzerTestOneInput(const uint8_t*, size_t)`; the same
// source builds either as a libFuzzer binary (-DMAV_FUZZ=ON, clang) or against driver_main.cpp
// (corpus replay plus seeded mutations, a CTest unit test). A harness lets only the error types
// a function documents pass: anything else that escapes (std::logic_error, a YAML exception, a
// bad_alloc from a length taken from the input) ends the run as a finding, like a crash.
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

namespace mav::fuzz {

/// The repository root: $MAV_SOURCE_DIR when set (ctest sets it), else the configure-time path.
inline std::filesystem::path source_dir() {
  if (const char* env = std::getenv("MAV_SOURCE_DIR"); env != nullptr && *env != '\0') return env;
  return MAV_FUZZ_SOURCE_DIR;
}

/// A private scratch directory of this process under $TMPDIR (or /tmp), made on first use and
/// removed at exit: readers that take a path get their input through files in it.
inline const std::filesystem::path& scratch_dir() {
  static const std::filesystem::path dir = [] {
    const char* tmp = std::getenv("TMPDIR");
    std::string pattern = std::string(tmp != nullptr && *tmp != '\0' ? tmp : "/tmp") + "/mav_fuzz_XXXXXX";
    if (::mkdtemp(pattern.data()) == nullptr) {
      std::perror("mkdtemp");
      std::abort();
    }
    return std::filesystem::path(pattern);
  }();
  static const struct Cleanup {
    ~Cleanup() {
      std::error_code ec;
      std::filesystem::remove_all(dir, ec);
    }
  } cleanup;
  return dir;
}

/// Writes `bytes` to `name` in the scratch directory (replacing it) and returns its path.
inline std::string write_scratch_file(const std::string& name, const std::uint8_t* data, std::size_t size) {
  const std::filesystem::path path = scratch_dir() / name;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  out.close();
  if (!out) {
    std::fprintf(stderr, "fuzz: cannot write %s\n", path.c_str());
    std::abort();
  }
  return path.string();
}

inline std::string write_scratch_file(const std::string& name, std::string_view text) {
  return write_scratch_file(name, reinterpret_cast<const std::uint8_t*>(text.data()), text.size());
}

/// Splits a fuzz input: a selector byte first (which target of a harness runs), then the rest.
struct Input {
  const std::uint8_t* data;
  std::size_t size;

  bool empty() const { return size == 0; }
  /// The first byte (0 when empty), consumed.
  std::uint8_t take_byte() {
    if (size == 0) return 0;
    const std::uint8_t b = *data;
    ++data;
    --size;
    return b;
  }
  std::string_view rest_text() const { return {reinterpret_cast<const char*>(data), size}; }
};

/// Reports a broken property (not a crash the sanitizers see) and aborts, so libFuzzer and the
/// driver both record the input.
[[noreturn]] inline void finding(const std::string& what) {
  std::fprintf(stderr, "fuzz finding: %s\n", what.c_str());
  std::fflush(stderr);
  std::abort();
}

}  // namespace mav::fuzz
