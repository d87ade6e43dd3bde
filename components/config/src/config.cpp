#include "mav_config/config.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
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

/// The distinct mappings and sequences of a document, each once however many aliases share it,
/// with how the first visit reached it (for error messages) and what it holds.
class ContainerGraph {
 public:
  static constexpr std::size_t kNone = static_cast<std::size_t>(-1);
  struct Container {
    YAML::Node node;
    std::size_t parent = kNone;  // the container it was first reached from
    bool in_sequence = false;    // reached as a sequence element (index) or a mapping's value (key)
    std::string key;             // that mapping key
    std::size_t index = 0;       // that sequence index
    std::vector<std::size_t> children;  // containers it holds, once per occurrence
    std::uint64_t scalars = 0;          // scalar and null values it holds
  };

  /// The id of `node` (a mapping or sequence), and whether it is new. Aliases are the same
  /// yaml-cpp node: equal by is(), bucketed by where the node starts in the text.
  std::pair<std::size_t, bool> intern(const YAML::Node& node) {
    auto& bucket = by_position_[node.Mark().pos];
    for (std::size_t id : bucket) {
      if (containers_[id].node.is(node)) return {id, false};
    }
    Container fresh;
    fresh.node = node;
    containers_.push_back(std::move(fresh));
    bucket.push_back(containers_.size() - 1);
    return {containers_.size() - 1, true};
  }
  Container& operator[](std::size_t id) { return containers_[id]; }
  std::size_t size() const { return containers_.size(); }

  /// "a.b[3].c" for a key of container `id`.
  std::string path_of(std::size_t id, const std::string& last_key) const {
    std::vector<std::string> parts{last_key};
    for (; id != kNone && containers_[id].parent != kNone; id = containers_[id].parent) {
      const Container& c = containers_[id];
      parts.push_back(c.in_sequence ? "[" + std::to_string(c.index) + "]" : "." + c.key);
    }
    std::string path;
    for (auto it = parts.rbegin(); it != parts.rend(); ++it) path += *it;
    if (!path.empty() && path[0] == '.') path.erase(0, 1);
    constexpr std::size_t kShownChars = 240;
    if (path.size() > kShownChars) path = "..." + path.substr(path.size() - kShownChars);
    return path;
  }

 private:
  std::vector<Container> containers_;
  std::map<int, std::vector<std::size_t>> by_position_;
};

/// Refuses a mapping that gives one key twice, and a document whose aliases expand past a bound
/// or into themselves. Duplicate keys: YAML 1.2 forbids them, but yaml-cpp keeps both and answers
/// lookups with the first (deploy/vehicle.yaml had each `backoff_s` twice, 0.1 and 0.5, and
/// nobody could tell which one ruled). Aliases are shared, not copied: aliases of aliases
/// ("billion laughs") or an alias inside its own anchor expand without end for whoever walks the
/// document. Each distinct container is visited once (iteratively: a fuzzed file nests deeply),
/// and the expanded size is counted over that graph: linear in the text. Walking the expansion
/// itself cost ~1 s per 100 000 nodes under ASan and made fuzz_config crawl.
void check_document(const YAML::Node& root, const std::string& file) {
  // No real config comes near this (the largest, deploy/all_in_one.yaml, has ~130 nodes).
  constexpr std::uint64_t kMaxExpandedNodes = 100'000;
  if (!root.IsMap() && !root.IsSequence()) return;
  ContainerGraph graph;
  graph.intern(root);
  std::vector<std::size_t> todo{0};
  while (!todo.empty()) {
    const std::size_t at = todo.back();
    todo.pop_back();
    const YAML::Node node = graph[at].node;
    const auto add = [&](const YAML::Node& child, bool in_sequence, const std::string& key, std::size_t index) {
      if (!child.IsMap() && !child.IsSequence()) {
        ++graph[at].scalars;
        return;
      }
      const auto [id, fresh] = graph.intern(child);
      graph[at].children.push_back(id);
      if (!fresh) return;
      ContainerGraph::Container& c = graph[id];
      c.parent = at;
      c.in_sequence = in_sequence;
      c.key = key;
      c.index = index;
      todo.push_back(id);
    };
    if (node.IsMap()) {
      std::map<std::string, int> first_line;
      for (const auto& kv : node) {
        const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : std::string();
        if (kv.first.IsScalar()) {
          const int line = kv.first.Mark().line + 1;
          const auto [it, fresh] = first_line.emplace(key, line);
          if (!fresh) {
            throw ConfigError(file, graph.path_of(at, (at == 0 ? "" : ".") + key), "each key once in a mapping",
                              "it twice (lines " + std::to_string(it->second) + " and " + std::to_string(line) + ")");
          }
        }
        add(kv.second, false, key, 0);
      }
    } else {
      for (std::size_t i = 0; i < node.size(); ++i) add(node[i], true, "", i);
    }
  }
  // Expanded size, post-order over the graph; reaching a container still open is an alias inside
  // its own anchor.
  enum class Visit : std::uint8_t { kNew, kOpen, kDone };
  std::vector<Visit> mark(graph.size(), Visit::kNew);
  std::vector<std::uint64_t> expanded(graph.size(), 0);
  std::vector<std::pair<std::size_t, std::size_t>> stack{{0, 0}};  // container, next child
  mark[0] = Visit::kOpen;
  while (!stack.empty()) {
    auto& [id, next] = stack.back();
    if (next < graph[id].children.size()) {
      const std::size_t child = graph[id].children[next++];
      if (mark[child] == Visit::kOpen) {
        throw ConfigError(file, graph.path_of(child, ""), "aliases that end (no anchor inside itself)",
                          "an alias to an enclosing anchor");
      }
      if (mark[child] == Visit::kNew) {
        mark[child] = Visit::kOpen;
        stack.emplace_back(child, 0);
      }
      continue;
    }
    std::uint64_t total = 1 + graph[id].scalars;
    for (std::size_t child : graph[id].children) total = std::min(total + expanded[child], kMaxExpandedNodes + 1);
    expanded[id] = total;
    mark[id] = Visit::kDone;
    stack.pop_back();
  }
  if (expanded[0] > kMaxExpandedNodes) {
    throw ConfigError(file, "", "at most " + std::to_string(kMaxExpandedNodes) + " nodes once aliases are expanded",
                      "more (aliases of aliases)");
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
    check_document(impl->node, path);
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
    check_document(impl->node, source_name);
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
