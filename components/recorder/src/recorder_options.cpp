#include "mav_recorder/recorder_options.hpp"

namespace mav::recorder {

void RecorderOptions::validate() const {
  if (out_path.empty()) throw config::ConfigError("recorder::RecorderOptions", "out", "a file path", "''");
  if (compression != "zstd" && compression != "lz4" && compression != "none") {
    throw config::ConfigError("recorder::RecorderOptions", "compression", "one of zstd, lz4, none", "'" + compression + "'");
  }
  config::check_in_range("recorder::RecorderOptions", "flush_period_s", flush_period_s, {0.1, 60.0});
  config::check_in_range("recorder::RecorderOptions", "max_queue_mib", max_queue_mib, {1.0, 16384.0});
}

RecorderOptions RecorderOptions::from_config(const config::Node& node) {
  RecorderOptions o;
  node.reject_unknown_keys({"out", "topics", "compression", "flush_period_s", "max_queue_mib"});
  o.out_path = node.require_string("out");
  o.topics = node.get_string_list("topics", o.topics);
  o.compression = node.get_enum("compression", o.compression, {"zstd", "lz4", "none"});
  o.flush_period_s = node.get_double("flush_period_s", o.flush_period_s, {0.1, 60.0});
  o.max_queue_mib = node.get_double("max_queue_mib", o.max_queue_mib, {1.0, 16384.0});
  o.validate();
  return o;
}

}  // namespace mav::recorder
