#include "mav_config/config.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <ios>
#include <map>
#include <utility>
#include <vector>
#include <sstream>

namespace mav::config {

namespace {


std::string scalar_text(const YAML::Node& n) {
  if (n.IsScalar()) return "'" + n.Scalar() + "'";
  if (n.IsSequence()) return "a list";
  if (n.IsMap()) return "a mapping";
  return "nothing";
}

/// Refuses a mapping that gives one key twice. YAML 1.2 forbids it, but yaml-cpp keeps both and
/// answers lookups with the first: deploy/vehicle.yaml had each `backoff_s` twice (0.1 and
/// 0.5) and nobody could tell which one ruled. Walks the tree iteratively (a fuzzed file can
/// nest deeply).
void check_unique_keys(const YAML::Node& root, const std::string& file) {
  // Aliases are shared, not copied: a file of aliases to aliases ("billion laughs") or to an
  // enclosing node would expand without end. No real config comes near this many nodes (the
  // largest, deploy/all_in_one.yaml, has ~130); at a million, every such file cost the fuzzer
  // ~1 s under ASan, which is what held fuzz_options to 63 inputs a second.
  constexpr std::size_t kMaxNodes = 100'000;
  // Every visited node and how it was reached; a key's path is spelled out only for the error
  // message. Building each node's path as it is visited cost O(depth^2) bytes: an anchor that
  // contains its own alias nests 100 000 deep, and the walk took over 13 s (fuzz_config).
  struct Step {
    YAML::Node node;
    std::size_t parent;  // index into steps; npos for the root
    bool in_sequence;    // reached as a sequence element (index) or as a mapping's value (key)
    YAML::Node key;      // the mapping's key node (a scalar; "" stands for any other key)
    std::size_t index;   // the sequence element's index
  };
  constexpr std::size_t kRoot = static_cast<std::size_t>(-1);
  std::vector<Step> steps{{root, kRoot, false, YAML::Node(""), 0}};
  std::vector<std::size_t> todo{0};
  const auto path_of = [&steps](std::size_t at, const std::string& last_key) {
    std::vector<std::string> parts{last_key};
    for (; at != kRoot && steps[at].parent != kRoot; at = steps[at].parent) {
      const Step& s = steps[at];
      parts.push_back(s.in_sequence ? "[" + std::to_string(s.index) + "]" : "." + s.key.Scalar());
    }
    std::string path;
    for (auto it = parts.rbegin(); it != parts.rend(); ++it) path += *it;
    if (!path.empty() && path[0] == '.') path.erase(0, 1);
    constexpr std::size_t kShownChars = 240;
    if (path.size() > kShownChars) path = "..." + path.substr(path.size() - kShownChars);
    return path;
  };
  while (!todo.empty()) {
    const std::size_t at = todo.back();
    todo.pop_back();
    const YAML::Node node = steps[at].node;
    const auto push = [&](const YAML::Node& child, bool in_sequence, const YAML::Node& key, std::size_t index) {
      if (steps.size() >= kMaxNodes) {
        throw ConfigError(file, "", "at most " + std::to_string(kMaxNodes) + " nodes once aliases are expanded",
                          "more (aliases of aliases, or one inside its own anchor)");
      }
      steps.push_back({child, at, in_sequence, key, index});
      todo.push_back(steps.size() - 1);
    };
    if (node.IsMap()) {
      std::map<std::string, int> first_line;
      for (const auto& kv : node) {
        if (kv.first.IsScalar()) {
          const std::string& key = kv.first.Scalar();
          const int line = kv.first.Mark().line + 1;
          const auto [it, fresh] = first_line.emplace(key, line);
          if (!fresh) {
            throw ConfigError(file, path_of(at, (at == 0 ? "" : ".") + key), "each key once in a mapping",
                              "it twice (lines " + std::to_string(it->second) + " and " + std::to_string(line) + ")");
          }
        }
        push(kv.second, false, kv.first.IsScalar() ? kv.first : YAML::Node(""), 0);
      }
    } else if (node.IsSequence()) {
      for (std::size_t i = 0; i < node.size(); ++i) push(node[i], true, YAML::Node(""), i);
    }
  }
}

}  // namespace

ConfigError::ConfigError(std::string file, std::string key, std::string expected, std::string got)
    : std::runtime_error(file + ": key '" + key + "': expected " + expected +
                         (got.empty() ? std::string() : ", got " + got)),
      file_(std::move(file)),
      key_(std::move(key)),
      expected_(std::move(expected)) {}

std::string format_number(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

void check_in_range(std::string_view owner, std::string_view key, double value, Range range, bool lower_open) {
  const bool above = lower_open ? value > range.min : value >= range.min;
  if (std::isfinite(value) && above && value <= range.max) return;
  std::string expected = "a number in " + describe(range);
  if (lower_open) expected[expected.find('[')] = '(';
  throw ConfigError(std::string(owner), std::string(key), expected, format_number(value));
}

std::string describe(Range range) {
  auto end = [](double v) { return std::isinf(v) ? std::string(v < 0 ? "-inf" : "inf") : format_number(v); };
  return "[" + end(range.min) + ", " + end(range.max) + "]";
}

struct Node::Impl {
  YAML::Node node;
};

Node::Node() : impl_(std::make_shared<Impl>()) {}
Node::~Node() = default;
Node::Node(const Node&) = default;
Node& Node::operator=(const Node&) = default;
Node::Node(std::shared_ptr<const Impl> impl, std::string file, std::string path)
    : impl_(std::move(impl)), file_(std::move(file)), path_(std::move(path)) {}

Node Node::load_file(const std::string& path) {
  // A directory opens as a stream on Linux and fails on the first read, inside yaml-cpp, which
  // then leaks its read buffer (`world: config/` in a sim config; found by
  // tests/fuzz/fuzz_options.cpp): refused before yaml-cpp sees it.
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw ConfigError(path, "", "a readable YAML file", "a directory");
  try {
    auto impl = std::make_shared<Impl>();
    impl->node = YAML::LoadFile(path);
    check_unique_keys(impl->node, path);
    return Node(impl, path, "");
  } catch (const YAML::BadFile&) {
    throw ConfigError(path, "", "a readable YAML file", "cannot open it");
  } catch (const YAML::ParserException& e) {
    throw ConfigError(path, "line " + std::to_string(e.mark.line + 1), "valid YAML", e.msg);
  } catch (const std::ios_base::failure& e) {
    // Any other read error of an opened file (EIO, ...) surfaces the same way.
    throw ConfigError(path, "", "a readable YAML file", std::string("a read error (") + e.what() + ")");
  }
}

Node Node::from_string(const std::string& yaml_text, const std::string& source_name) {
  try {
    auto impl = std::make_shared<Impl>();
    impl->node = YAML::Load(yaml_text);
    check_unique_keys(impl->node, source_name);
    return Node(impl, source_name, "");
  } catch (const YAML::ParserException& e) {
    throw ConfigError(source_name, "line " + std::to_string(e.mark.line + 1), "valid YAML", e.msg);
  }
}

std::string Node::path_of(std::string_view key) const {
  if (path_.empty()) return std::string(key);
  if (key.empty()) return path_;
  return path_ + "." + std::string(key);
}

void Node::fail(std::string_view key, const std::string& expected, const std::string& got) const {
  throw ConfigError(file_, path_of(key), expected, got);
}

bool Node::is_null() const { return !impl_->node.IsDefined() || impl_->node.IsNull(); }
bool Node::is_map() const { return impl_->node.IsMap(); }
bool Node::is_sequence() const { return impl_->node.IsSequence(); }
std::size_t Node::size() const { return impl_->node.size(); }

bool Node::has(std::string_view key) const {
  if (!impl_->node.IsMap()) return false;
  YAML::Node v = impl_->node[std::string(key)];
  return v.IsDefined() && !v.IsNull();
}

std::vector<std::string> Node::keys() const {
  std::vector<std::string> out;
  if (!impl_->node.IsMap()) return out;
  // A key that is a list, a mapping or null (`[a, b]: 1`, `? {x: 1}`, `~: 1`) is valid YAML but
  // names no option; as<std::string>() would throw yaml-cpp's "bad conversion", which names
  // neither file nor key (found by tests/fuzz/fuzz_config.cpp).
  for (const auto& kv : impl_->node) {
    if (!kv.first.IsScalar()) fail("", "a mapping whose keys are plain names", scalar_text(kv.first) + " as a key");
    out.push_back(kv.first.Scalar());
  }
  return out;
}

Node Node::child(std::string_view key, bool required) const {
  auto impl = std::make_shared<Impl>();
  if (has(key)) {
    impl->node = impl_->node[std::string(key)];
  } else if (required) {
    fail(key, "a mapping or list (required key is missing)");
  }
  return Node(impl, file_, path_of(key));
}

Node Node::at(std::size_t i) const {
  if (!impl_->node.IsSequence() || i >= impl_->node.size()) {
    fail("", "a list with at least " + std::to_string(i + 1) + " elements");
  }
  auto impl = std::make_shared<Impl>();
  impl->node = impl_->node[i];
  return Node(impl, file_, path_ + "[" + std::to_string(i) + "]");
}

std::string Node::as_string() const {
  if (!impl_->node.IsScalar()) fail("", "a string", scalar_text(impl_->node));
  return impl_->node.Scalar();
}

namespace {

double parse_double(const Node& owner, const YAML::Node& v, std::string_view key, Range range) {
  double out = 0.0;
  if (!v.IsScalar() || !YAML::convert<double>::decode(v, out) || std::isnan(out)) {
    owner.fail(key, "a number in " + describe(range), scalar_text(v));
  }
  if (out < range.min || out > range.max) {
    owner.fail(key, "a number in " + describe(range), format_number(out));
  }
  return out;
}

std::int64_t parse_int(const Node& owner, const YAML::Node& v, std::string_view key, Range range) {
  long long out = 0;
  if (!v.IsScalar() || !YAML::convert<long long>::decode(v, out)) {
    owner.fail(key, "an integer in " + describe(range), scalar_text(v));
  }
  if (static_cast<double>(out) < range.min || static_cast<double>(out) > range.max) {
    owner.fail(key, "an integer in " + describe(range), std::to_string(out));
  }
  return out;
}

}  // namespace

double Node::get_double(std::string_view key, double default_value, Range range) const {
  if (!has(key)) return default_value;
  return parse_double(*this, impl_->node[std::string(key)], key, range);
}

double Node::require_double(std::string_view key, Range range) const {
  if (!has(key)) fail(key, "a number in " + describe(range) + " (required key is missing)");
  return parse_double(*this, impl_->node[std::string(key)], key, range);
}

std::int64_t Node::get_int(std::string_view key, std::int64_t default_value, Range range) const {
  if (!has(key)) return default_value;
  return parse_int(*this, impl_->node[std::string(key)], key, range);
}

std::int64_t Node::require_int(std::string_view key, Range range) const {
  if (!has(key)) fail(key, "an integer in " + describe(range) + " (required key is missing)");
  return parse_int(*this, impl_->node[std::string(key)], key, range);
}

bool Node::get_bool(std::string_view key, bool default_value) const {
  if (!has(key)) return default_value;
  const YAML::Node v = impl_->node[std::string(key)];
  bool out = false;
  if (!v.IsScalar() || !YAML::convert<bool>::decode(v, out)) fail(key, "true or false", scalar_text(v));
  return out;
}

std::string Node::get_string(std::string_view key, const std::string& default_value) const {
  if (!has(key)) return default_value;
  const YAML::Node v = impl_->node[std::string(key)];
  if (!v.IsScalar()) fail(key, "a string", scalar_text(v));
  return v.Scalar();
}

std::string Node::require_string(std::string_view key) const {
  if (!has(key)) fail(key, "a string (required key is missing)");
  return get_string(key, "");
}

std::string Node::get_enum(std::string_view key, const std::string& default_value,
                           const std::vector<std::string>& allowed) const {
  const std::string v = get_string(key, default_value);
  for (const auto& a : allowed) {
    if (a == v) return v;
  }
  std::string choices;
  for (const auto& a : allowed) choices += (choices.empty() ? "" : "|") + a;
  fail(key, "one of " + choices, "'" + v + "'");
}

std::vector<double> Node::get_double_list(std::string_view key, std::vector<double> default_value,
                                          std::optional<std::size_t> exact_size) const {
  if (!has(key)) return default_value;
  const YAML::Node v = impl_->node[std::string(key)];
  const std::string want =
      exact_size ? "a list of " + std::to_string(*exact_size) + " numbers" : std::string("a list of numbers");
  if (!v.IsSequence()) fail(key, want, scalar_text(v));
  if (exact_size && v.size() != *exact_size) fail(key, want, std::to_string(v.size()) + " elements");
  std::vector<double> out;
  for (std::size_t i = 0; i < v.size(); ++i) {
    double d = 0.0;
    if (!v[i].IsScalar() || !YAML::convert<double>::decode(v[i], d) || std::isnan(d)) {
      fail(std::string(key) + "[" + std::to_string(i) + "]", "a number", scalar_text(v[i]));
    }
    out.push_back(d);
  }
  return out;
}

std::vector<std::string> Node::get_string_list(std::string_view key,
                                               std::vector<std::string> default_value) const {
  if (!has(key)) return default_value;
  const YAML::Node v = impl_->node[std::string(key)];
  if (!v.IsSequence()) fail(key, "a list of strings", scalar_text(v));
  std::vector<std::string> out;
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (!v[i].IsScalar()) fail(std::string(key) + "[" + std::to_string(i) + "]", "a string", scalar_text(v[i]));
    out.push_back(v[i].Scalar());
  }
  return out;
}

void Node::reject_unknown_keys(const std::vector<std::string>& allowed) const {
  for (const auto& k : keys()) {
    bool known = false;
    for (const auto& a : allowed) known = known || a == k;
    if (!known) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      fail(k, "a known key (one of: " + list + ")", "unknown key");
    }
  }
}

}  // namespace mav::config
