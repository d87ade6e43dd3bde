#pragma once
// The trajectory library on disk: a line-oriented text file, so that it can be diffed, read by
// eye and checked in. Format version 1, one record per line, fields separated by one space,
// numbers in the shortest form that reads back to the same double (std::to_chars), so the same
// library always gives the same bytes:
//
//   # <comment lines, only before the format line>
//   format mav_planner_library 1
//   option speed_mps <v>            (the LibraryOptions the library was built with, all 8 keys,
//   option max_bank_rad <v>          in this order)
//   option max_yaw_rate_radps <v>
//   option segments <n>
//   option choices <n>
//   option length_m <v>
//   option spacing_m <v>
//   option budget <n>
//   kappa_max_per_m <v>
//   mother_size <n>
//   trajectories <n>
//   samples_per_trajectory <n>
//   then per trajectory, in pick order:
//   trajectory <k> mother <mother_index> steps <i_0> ... <i_{segments-1}>
//   sample <s_m> <x_m> <y_m> <yaw_rad>      (samples_per_trajectory lines)
//   checksum fnv1a64 <16 lower-case hex digits>
//
// The checksum is 64-bit FNV-1a over every byte before the checksum line. load_library checks
// the structure first (so a truncated, re-versioned or NaN-carrying file gets that message),
// then the checksum, then that every trajectory matches its mother index: the samples are
// recomputed from the options and must agree to 1e-9 m / rad. save_library writes a temporary
// file beside the target and renames it over the target, so a reader never sees half a file.
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>

#include "mav_planner/library.hpp"

namespace mav::planner {

inline constexpr int kLibraryFormatVersion = 1;

/// A library file that cannot be read or written. what() reads "<file>: <what is wrong>".
class LibraryError : public std::runtime_error {
 public:
  LibraryError(std::string file, const std::string& message);
  const std::string& file() const { return file_; }

 private:
  std::string file_;
};

/// 64-bit FNV-1a of `bytes` (offset basis 14695981039346656037, prime 1099511628211).
std::uint64_t fnv1a64(std::string_view bytes);

/// The file's text (exactly what save_library writes).
std::string library_to_text(const TrajectoryLibrary& library);
/// Parses and checks the text; `source_name` names the file in errors. Throws LibraryError.
TrajectoryLibrary library_from_text(const std::string& text, const std::string& source_name);

/// Writes `library` to `path` atomically (temporary file + rename). Throws LibraryError.
void save_library(const std::string& path, const TrajectoryLibrary& library);
/// Reads a library written by save_library. Throws LibraryError naming the file and what is wrong
/// (missing or empty file, unsupported version, malformed or truncated record, wrong count,
/// non-finite number, checksum mismatch, samples that do not match their mother index).
TrajectoryLibrary load_library(const std::string& path);

}  // namespace mav::planner
