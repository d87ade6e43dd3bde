// Harness: YAML text through mav_config, the loader of every config file. Node::from_string
// must parse or throw ConfigError; then every accessor is applied to every key of the tree (to
// a bounded depth and node count: aliases can make the graph cyclic or exponentially wide) with the types components ask for. Each
// accessor must return a value or throw ConfigError: a YAML exception, std::out_of_range and
// the like escaping from mav_config would end a component with a message that names no file
// and no key.
#include <string>
#include <vector>

#include "fuzz_support.hpp"
#include "mav_config/config.hpp"
#include "mav_config/transform.hpp"

namespace {

using mav::config::ConfigError;
using mav::config::Node;

template <class F>
void refused_or_ok(F&& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    if (std::string(e.what()).empty()) mav::fuzz::finding("ConfigError without a message");
  }
}

void exercise_key(const Node& n, const std::string& key) {
  refused_or_ok([&] { (void)n.get_double(key, 0.0); });
  refused_or_ok([&] { (void)n.get_double(key, 0.0, {0.0, 1.0}); });
  refused_or_ok([&] { (void)n.require_double(key, {-1e9, 1e9}); });
  refused_or_ok([&] { (void)n.get_int(key, 0); });
  refused_or_ok([&] { (void)n.require_int(key, {0, 1e9}); });
  refused_or_ok([&] { (void)n.get_bool(key, false); });
  refused_or_ok([&] { (void)n.get_string(key, ""); });
  refused_or_ok([&] { (void)n.require_string(key); });
  refused_or_ok([&] { (void)n.get_enum(key, "a", {"a", "b"}); });
  refused_or_ok([&] { (void)n.get_double_list(key, {}); });
  refused_or_ok([&] { (void)n.get_double_list(key, {}, 3); });
  refused_or_ok([&] { (void)n.get_string_list(key, {}); });
  refused_or_ok([&] { (void)mav::config::get_transform(n.child(key, false), Eigen::Isometry3d::Identity()); });
}

void walk(const Node& n, int depth, int& budget) {
  if (depth > 8 || --budget < 0) return;
  (void)n.is_null();
  (void)n.size();
  refused_or_ok([&] { (void)n.as_string(); });
  refused_or_ok([&] { n.reject_unknown_keys({"a", "b"}); });
  if (n.is_map()) {
    std::vector<std::string> keys;
    refused_or_ok([&] { keys = n.keys(); });
    for (const std::string& k : keys) {
      exercise_key(n, k);
      refused_or_ok([&] { walk(n.child(k), depth + 1, budget); });
    }
    exercise_key(n, "absent_key");
  } else if (n.is_sequence()) {
    for (std::size_t i = 0; i < n.size() && i < 16; ++i) refused_or_ok([&] { walk(n.at(i), depth + 1, budget); });
    refused_or_ok([&] { (void)n.at(n.size()); });
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  int budget = 256;
  try {
    walk(Node::from_string(text, "fuzz.yaml"), 0, budget);
  } catch (const ConfigError&) {
  }
  return 0;
}
