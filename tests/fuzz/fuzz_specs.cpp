// Harness: the small text formats read from the command line, deploy files and flight logs. The
// first byte picks the parser, the rest is its text:
//   0 runtime::parse_link_spec ("loss=10,delay_ms=20,...", `mav launch --link`, deploy `link:`):
//     LinkSpecError or options whose canonical spec (to_link_spec) parses back to itself
//   1 sensors::PathSpec::parse ("weave:speed_mps=1.5,...", `mav dataset synth --path`):
//     ConfigError or a spec whose to_string() parses back to itself
//   2 mcap::parse_compression_option ("zstd", recorder `compression:`): std::invalid_argument
//   3 sensors::parse_export_format ("euroc" | "tum"): ConfigError
//   4 controller::read_flight_log_csv (the system-identification flight logs): FlightLogError
#include <sstream>
#include <string>

#include "fuzz_support.hpp"
#include "mav_config/config.hpp"
#include "mav_controller/flight_log.hpp"
#include "mav_mcap/compression.hpp"
#include "mav_runtime/link_emulation.hpp"
#include "mav_sensors/dataset_export.hpp"
#include "mav_sensors/path_spec.hpp"

namespace {

void link_spec(const std::string& text) {
  mav::runtime::LinkEmulationOptions options;
  try {
    options = mav::runtime::parse_link_spec(text);
  } catch (const mav::runtime::LinkSpecError&) {
    return;
  }
  const std::string canonical = mav::runtime::to_link_spec(options);
  std::string again;
  try {
    again = mav::runtime::to_link_spec(mav::runtime::parse_link_spec(canonical));
  } catch (const mav::runtime::LinkSpecError& e) {
    mav::fuzz::finding("to_link_spec wrote '" + canonical + "', which parse_link_spec refuses: " + e.what());
  }
  if (again != canonical) mav::fuzz::finding("link spec '" + canonical + "' reads back as '" + again + "'");
}

void path_spec(const std::string& text) {
  mav::sensors::PathSpec spec;
  try {
    spec = mav::sensors::PathSpec::parse(text);
  } catch (const mav::config::ConfigError&) {
    return;
  }
  const std::string canonical = spec.to_string();
  std::string again;
  try {
    again = mav::sensors::PathSpec::parse(canonical).to_string();
  } catch (const mav::config::ConfigError& e) {
    mav::fuzz::finding("PathSpec::to_string wrote '" + canonical + "', which parse refuses: " + e.what());
  }
  if (again != canonical) mav::fuzz::finding("path spec '" + canonical + "' reads back as '" + again + "'");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  mav::fuzz::Input in{data, size};
  const std::uint8_t selector = in.take_byte();
  const std::string text(in.rest_text());
  switch (selector % 5) {
    case 0:
      link_spec(text);
      break;
    case 1:
      path_spec(text);
      break;
    case 2:
      try {
        (void)mav::mcap::option_name(mav::mcap::parse_compression_option(text));
      } catch (const std::invalid_argument&) {
      }
      break;
    case 3:
      try {
        (void)mav::sensors::export_format_name(mav::sensors::parse_export_format(text));
      } catch (const mav::config::ConfigError&) {
      }
      break;
    case 4:
      try {
        std::istringstream stream(text);
        (void)mav::controller::read_flight_log_csv(stream, "fuzz.csv");
      } catch (const mav::controller::FlightLogError&) {
      }
      break;
  }
  return 0;
}
