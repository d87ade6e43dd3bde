#include "mav_config/config.hpp"
#include <functional>

#include <gtest/gtest.h>

#include <fstream>

using mav::config::ConfigError;
using mav::config::Node;

namespace {

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(Config, ReadsValuesAndDefaults) {
  const Node n = Node::from_string("rate_hz: 20\nname: cam\nnested: {gain: 0.5, on: true}\nk: [1, 2, 3]\n", "t.yaml");
  EXPECT_DOUBLE_EQ(n.get_double("rate_hz", 15.0, {0, 100}), 20.0);
  EXPECT_DOUBLE_EQ(n.get_double("missing", 15.0), 15.0);
  EXPECT_EQ(n.get_string("name", ""), "cam");
  EXPECT_TRUE(n.child("nested").get_bool("on", false));
  EXPECT_DOUBLE_EQ(n.child("nested").get_double("gain", 0), 0.5);
  EXPECT_EQ(n.get_double_list("k", {}, 3), (std::vector<double>{1, 2, 3}));
  EXPECT_EQ(n.get_int("absent", 7), 7);
}

TEST(Config, OutOfRangeNamesFileKeyAndRange) {
  const Node n = Node::from_string("nested: {gain: 5}\n", "cam.yaml");
  const std::string msg = error_of([&] { n.child("nested").get_double("gain", 0.0, {0.0, 1.0}); });
  EXPECT_EQ(msg, "cam.yaml: key 'nested.gain': expected a number in [0, 1], got 5");
}

TEST(Config, WrongTypeAndMissingRequired) {
  const Node n = Node::from_string("rate_hz: fast\nflag: maybe\n", "c.yaml");
  EXPECT_NE(error_of([&] { n.get_double("rate_hz", 1.0); }).find("key 'rate_hz': expected a number"),
            std::string::npos);
  EXPECT_NE(error_of([&] { n.get_bool("flag", false); }).find("expected true or false, got 'maybe'"),
            std::string::npos);
  EXPECT_NE(error_of([&] { n.require_string("topic"); }).find("required key is missing"), std::string::npos);
  EXPECT_NE(error_of([&] { n.get_int("rate_hz", 1); }).find("an integer"), std::string::npos);
}

TEST(Config, NanIsRejected) {
  const Node n = Node::from_string("x: .nan\n", "n.yaml");
  EXPECT_NE(error_of([&] { n.get_double("x", 0.0); }).find("key 'x'"), std::string::npos);
}

TEST(Config, EnumAndListSize) {
  const Node n = Node::from_string("mode: fast\nk: [1, 2]\n", "e.yaml");
  EXPECT_EQ(error_of([&] { n.get_enum("mode", "multi", {"multi", "single"}); }),
            "e.yaml: key 'mode': expected one of multi|single, got 'fast'");
  EXPECT_EQ(error_of([&] { n.get_double_list("k", {}, 3); }),
            "e.yaml: key 'k': expected a list of 3 numbers, got 2 elements");
}

TEST(Config, UnknownKeyIsATypo) {
  const Node n = Node::from_string("rate_hz: 1\nrat_hz: 2\n", "u.yaml");
  EXPECT_NE(error_of([&] { n.reject_unknown_keys({"rate_hz"}); }).find("key 'rat_hz'"), std::string::npos);
}

TEST(Config, SyntaxErrorNamesLine) {
  const std::string path = ::testing::TempDir() + "/bad.yaml";
  std::ofstream(path) << "a: 1\nb: [1, 2\nc: 3\n";
  const std::string msg = error_of([&] { Node::load_file(path); });
  EXPECT_NE(msg.find(path + ": key 'line "), std::string::npos) << msg;
  EXPECT_NE(msg.find("expected valid YAML"), std::string::npos) << msg;
  EXPECT_NE(error_of([&] { Node::load_file("/nonexistent/x.yaml"); }).find("cannot open it"), std::string::npos);
}

TEST(Config, SequenceAccess) {
  const Node n = Node::from_string("items: [{name: a}, {name: b}]\n", "s.yaml");
  const Node items = n.child("items");
  ASSERT_TRUE(items.is_sequence());
  ASSERT_EQ(items.size(), 2u);
  EXPECT_EQ(items.at(1).get_string("name", ""), "b");
  EXPECT_EQ(items.at(1).path_of("name"), "items[1].name");
}

// A key that is a list, a mapping or null is valid YAML but no option name: refused with a
// ConfigError, not yaml-cpp's bad-conversion exception (found by tests/fuzz/fuzz_config.cpp).
TEST(Config, NonScalarKeyIsRefusedWithFileAndKind) {
  for (const char* text : {"[a, b]: 1\n", "? {x: 1}\n: 2\n", "~: 3\n"}) {
    const Node n = Node::from_string(text, "keys.yaml");
    const std::string e = error_of([&] { n.reject_unknown_keys({"a"}); });
    EXPECT_NE(e.find("keys.yaml"), std::string::npos) << text << ": " << e;
    EXPECT_NE(e.find("as a key"), std::string::npos) << text << ": " << e;
  }
  EXPECT_EQ(Node::from_string("a: 1\nb: 2\n", "keys.yaml").keys(), (std::vector<std::string>{"a", "b"}));
}

// A directory opens as a stream and fails on reading, inside yaml-cpp: a ConfigError naming the
// path, not std::ios_base::failure (found by tests/fuzz/fuzz_options.cpp with `world: config/`).
TEST(Config, DirectoryIsNotAYamlFile) {
  const std::string dir = ::testing::TempDir();
  const std::string e = error_of([&] { (void)Node::load_file(dir); });
  EXPECT_NE(e.find(dir), std::string::npos) << e;
  EXPECT_NE(e.find("expected a readable YAML file, got a directory"), std::string::npos) << e;
}

// yaml-cpp keeps both entries of a repeated key and answers with the first (deploy/vehicle.yaml
// had each backoff_s twice, 0.1 and 0.5): refused, naming both lines and the key's path.
TEST(Config, RepeatedKeyIsRefusedWithBothLines) {
  try {
    mav::config::Node::from_string("restart:\n  backoff_s: 0.1\n  max: 3\n  backoff_s: 0.5\n", "deploy.yaml");
    FAIL() << "a repeated key was accepted";
  } catch (const mav::config::ConfigError& e) {
    EXPECT_STREQ(e.what(), "deploy.yaml: key 'restart.backoff_s': expected each key once in a mapping, got it twice "
                           "(lines 2 and 4)");
  }
  // In a mapping inside a list too, named with the element's index; the same key in two
  // mappings is fine.
  try {
    mav::config::Node::from_string("hosts:\n  - {a: 1}\n  - {b: {a: 1, a: 2}}\n", "x.yaml");
    FAIL() << "a repeated key in a list was accepted";
  } catch (const mav::config::ConfigError& e) {
    EXPECT_EQ(e.key(), "hosts[1].b.a");
  }
  EXPECT_NO_THROW(mav::config::Node::from_string("a: {k: 1}\nb: {k: 2}\n", "x.yaml"));
}

TEST(Config, AliasExpansionIsBounded) {
  std::string yaml = "a0: &a0 [x, x, x, x, x, x, x, x, x, x]\n";
  for (int i = 1; i <= 7; ++i) {
    yaml += "a" + std::to_string(i) + ": &a" + std::to_string(i) + " [";
    for (int k = 0; k < 10; ++k) yaml += std::string(k ? ", " : "") + "*a" + std::to_string(i - 1);
    yaml += "]\n";
  }
  EXPECT_THROW(mav::config::Node::from_string(yaml, "laughs.yaml"), mav::config::ConfigError);
  // Four levels (10^4 leaves, ~11 000 nodes expanded) is a large but legitimate file.
  std::string small = "a0: &a0 [x, x, x, x, x, x, x, x, x, x]\n";
  for (int i = 1; i <= 3; ++i) {
    small += "a" + std::to_string(i) + ": &a" + std::to_string(i) + " [";
    for (int k = 0; k < 10; ++k) small += std::string(k ? ", " : "") + "*a" + std::to_string(i - 1);
    small += "]\n";
  }
  EXPECT_NO_THROW(mav::config::Node::from_string(small, "many_aliases.yaml"));
}

// An anchor holding its own alias is an endless nesting; found by fuzz_config as a 77-byte file
// that took over 13 s (the check walked the expansion, building each node's path). Refused as
// such, naming the anchor, after visiting each distinct container once.
TEST(Config, AnAnchorInsideItselfIsRefused) {
  const std::string yaml = "a: &x {b: [1, 2.5, {in: *x}]}\nc: *x\n";
  try {
    mav::config::Node::from_string(yaml, "self.yaml");
    FAIL() << "a self-referencing anchor was accepted";
  } catch (const mav::config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("an alias to an enclosing anchor"), std::string::npos) << e.what();
    EXPECT_EQ(e.key(), "a");
  }
  // One anchor used many times without nesting in itself is fine (each use is the same node).
  EXPECT_NO_THROW(mav::config::Node::from_string("base: &b {k: 1}\nx: *b\ny: [*b, *b, {z: *b}]\n", "shared.yaml"));
}
