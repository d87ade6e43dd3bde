// Harness: the planner's trajectory library file (config/planner/library*.txt, read by the
// planner node and `mav fly`) through planner::library_from_text. The first byte's bit 0 asks
// the harness to replace the checksum line by the right one for the text before it, so that
// mutations get past the checksum to the structure and the recomputed-sample checks behind it.
// It must return a library or throw LibraryError (a ConfigError for options out of range).
#include <cstdio>
#include <string>

#include "fuzz_support.hpp"
#include "mav_config/config.hpp"
#include "mav_planner/library_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  mav::fuzz::Input in{data, size};
  const bool fix_checksum = (in.take_byte() & 1) != 0;
  std::string text(in.rest_text());
  if (fix_checksum) {
    const std::size_t at = text.rfind("checksum ");
    if (at != std::string::npos && (at == 0 || text[at - 1] == '\n')) text.resize(at);
    char line[64];
    std::snprintf(line, sizeof(line), "checksum fnv1a64 %016llx\n",
                  static_cast<unsigned long long>(mav::planner::fnv1a64(text)));
    text += line;
  }
  try {
    const mav::planner::TrajectoryLibrary library = mav::planner::library_from_text(text, "fuzz_library.txt");
    // What the planner reads of it: every trajectory distance and its reach.
    if (library.size() > 0) (void)library.distance(library.size() - 1, 0);
    (void)library.max_reach_m;
  } catch (const mav::planner::LibraryError&) {
  } catch (const mav::config::ConfigError&) {
  }
  return 0;
}
