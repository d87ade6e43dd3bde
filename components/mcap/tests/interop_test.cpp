// Interop: files written by mav::mcap::Writer are read by an independent implementation, the
// official TypeScript @mcap/core (tests/interop/mcap/read_mcap.mjs, pinned in its
// package-lock.json), and every schema, channel and message must come back intact.
#include <gtest/gtest.h>
#include <openssl/evp.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>

#include "mav_mcap/reader.hpp"
#include "test_support.hpp"

namespace mav::mcap {
namespace {

std::string source_dir() {
  const char* env = std::getenv("MAV_SOURCE_DIR");
  return env && *env ? env : MAV_MCAP_TEST_SOURCE_DIR;
}

std::string interop_dir() { return source_dir() + "/tests/interop/mcap"; }

std::string hex(const std::uint8_t* p, std::size_t n) {
  static const char* kHex = "0123456789abcdef";
  std::string s;
  s.reserve(2 * n);
  for (std::size_t i = 0; i < n; ++i) {
    s += kHex[p[i] >> 4];
    s += kHex[p[i] & 0xF];
  }
  return s;
}

std::string sha256_hex(const std::vector<std::uint8_t>& data) {
  unsigned char md[EVP_MAX_MD_SIZE];
  unsigned int len = 0;
  if (EVP_Digest(data.data(), data.size(), md, &len, EVP_sha256(), nullptr) != 1) return "EVP_Digest failed";
  return hex(md, len);
}

struct NodeRun {
  int status = -1;
  std::string out, err;
};

NodeRun run_reader(const std::string& file, const std::string& mode, const test::TempDir& dir) {
  const std::string err_path = dir.file("node_stderr.txt");
  const std::string cmd = "node '" + interop_dir() + "/read_mcap.mjs' '" + file + "' --mode " + mode + " 2>'" + err_path + "'";
  NodeRun r;
  FILE* p = ::popen(cmd.c_str(), "r");
  if (!p) {
    r.err = "popen failed for: " + cmd;
    return r;
  }
  char buf[65536];
  std::size_t n = 0;
  while ((n = std::fread(buf, 1, sizeof(buf), p)) > 0) r.out.append(buf, n);
  r.status = ::pclose(p);
  const auto e = test::read_bytes(err_path);
  r.err.assign(e.begin(), e.end());
  return r;
}

void require_node_modules() {
  const std::string marker = interop_dir() + "/node_modules/@mcap/core/package.json";
  ASSERT_TRUE(std::filesystem::exists(marker))
      << "the independent MCAP reader is not installed (" << marker
      << " missing): run tests/interop/mcap/install.sh (deploy/setup.sh does)";
  ASSERT_EQ(std::system("node --version >/dev/null 2>&1"), 0) << "node (Node.js >= 18) is not on PATH";
}

using Key = std::pair<std::uint16_t, std::uint32_t>;  // (channel, sequence): unique per message here

void expect_message(const nlohmann::json& j, const test::TestMessage& m, const std::string& where) {
  EXPECT_EQ(j.at("channel").get<int>(), m.channel_id) << where;
  EXPECT_EQ(j.at("sequence").get<std::uint32_t>(), m.sequence) << where;
  EXPECT_EQ(std::stoull(j.at("log_time").get<std::string>()), m.log_time_ns) << where;
  EXPECT_EQ(std::stoull(j.at("publish_time").get<std::string>()), m.publish_time_ns) << where;
  EXPECT_EQ(j.at("size").get<std::size_t>(), m.data.size()) << where;
  EXPECT_EQ(j.at("sha256").get<std::string>(), sha256_hex(m.data)) << where;
}

void expect_schemas_and_channels(const nlohmann::json& d, const test::TestRecording& rec) {
  ASSERT_EQ(d.at("schemas").size(), 2u);
  for (const auto& s : d.at("schemas")) {
    const bool image = s.at("id").get<int>() == rec.schema_image;
    const std::string& text = image ? test::kImageSchemaText : test::kSmallSchemaText;
    EXPECT_EQ(s.at("name").get<std::string>(), image ? "mav_msgs/msg/Image" : "mav_msgs/msg/State");
    EXPECT_EQ(s.at("encoding").get<std::string>(), "ros2msg");
    EXPECT_EQ(s.at("data_hex").get<std::string>(), hex(reinterpret_cast<const std::uint8_t*>(text.data()), text.size()));
  }
  ASSERT_EQ(d.at("channels").size(), 3u);
  std::map<int, nlohmann::json> by_id;
  for (const auto& c : d.at("channels")) by_id[c.at("id").get<int>()] = c;
  EXPECT_EQ(by_id.at(rec.ch_camera).at("topic"), "/camera/front");
  EXPECT_EQ(by_id.at(rec.ch_camera).at("schema_id").get<int>(), rec.schema_image);
  EXPECT_EQ(by_id.at(rec.ch_camera).at("metadata").at("offered_qos_profiles"), "- history: 1");
  EXPECT_EQ(by_id.at(rec.ch_imu).at("topic"), "/imu");
  EXPECT_EQ(by_id.at(rec.ch_imu).at("schema_id").get<int>(), rec.schema_small);
  EXPECT_EQ(by_id.at(rec.ch_state).at("message_encoding"), "cdr");
  EXPECT_EQ(by_id.at(rec.ch_state).at("metadata").size(), 2u);
}

class Interop : public ::testing::TestWithParam<std::string> {};

TEST_P(Interop, OfficialTypeScriptReaderReadsEverything) {
  require_node_modules();
  if (HasFatalFailure()) return;
  test::TempDir dir;
  const std::string path = dir.file("interop.mcap");
  WriterOptions o;
  o.compression = GetParam();
  o.chunk_size_bytes = 16 * 1024;
  const test::TestRecording rec = test::write_recording(path, o, 600, 21);
  std::map<Key, const test::TestMessage*> expected;
  for (const auto& m : rec.messages) expected[{m.channel_id, m.sequence}] = &m;
  ASSERT_EQ(expected.size(), rec.messages.size());

  // Indexed: Footer -> summary -> chunk indexes, CRCs validated, messages in log-time order.
  {
    const NodeRun r = run_reader(path, "indexed", dir);
    ASSERT_EQ(r.status, 0) << r.err;
    const nlohmann::json d = nlohmann::json::parse(r.out);
    EXPECT_EQ(d.at("reader"), "indexed");
    EXPECT_EQ(d.at("header").at("profile"), "ros2");
    EXPECT_EQ(d.at("header").at("library"), default_library_name());
    expect_schemas_and_channels(d, rec);
    const std::string stored = GetParam() == "none" ? "" : GetParam();  // the Chunk record's name
    EXPECT_EQ(d.at("chunk_compressions"), nlohmann::json::array({stored}));
    EXPECT_GT(d.at("chunk_count").get<int>(), 10);
    EXPECT_EQ(d.at("statistics").at("message_count"), std::to_string(rec.messages.size()));
    const auto& msgs = d.at("messages");
    ASSERT_EQ(msgs.size(), rec.messages.size());
    std::uint64_t last_t = 0;
    for (const auto& j : msgs) {
      const Key k{j.at("channel").get<std::uint16_t>(), j.at("sequence").get<std::uint32_t>()};
      ASSERT_TRUE(expected.count(k)) << j.dump();
      expect_message(j, *expected.at(k), j.dump());
      const std::uint64_t t = std::stoull(j.at("log_time").get<std::string>());
      EXPECT_GE(t, last_t);
      last_t = t;
    }
    std::map<std::string, int> counts;
    for (const auto& m : rec.messages) ++counts[std::to_string(m.channel_id)];
    for (const auto& [ch, n] : counts) EXPECT_EQ(d.at("message_counts").at(ch).get<int>(), n) << ch;
  }

  // Streaming: every record in file order, chunk CRCs validated.
  {
    const NodeRun r = run_reader(path, "stream", dir);
    ASSERT_EQ(r.status, 0) << r.err;
    const nlohmann::json d = nlohmann::json::parse(r.out);
    EXPECT_TRUE(d.at("complete").get<bool>());
    expect_schemas_and_channels(d, rec);
    const auto& msgs = d.at("messages");
    ASSERT_EQ(msgs.size(), rec.messages.size());
    for (std::size_t i = 0; i < msgs.size(); ++i) expect_message(msgs[i], rec.messages[i], "file-order message " + std::to_string(i));
  }

  // A recording cut inside a chunk: the official streaming reader recovers exactly what ours does.
  {
    Reader full;
    full.open(path);
    const ChunkIndex& ci = full.chunk_indexes().at(5);
    const std::vector<std::uint8_t> bytes = test::read_bytes(path);
    const std::string cut = dir.file("cut.mcap");
    test::write_bytes(cut, bytes.data(), ci.chunk_start_offset + ci.chunk_length / 2);
    Reader r;
    r.open(cut);
    const test::ReadBack ours = test::read_back(r);
    ASSERT_FALSE(ours.messages.empty());
    const NodeRun n = run_reader(cut, "auto", dir);
    ASSERT_EQ(n.status, 0) << n.err;
    const nlohmann::json d = nlohmann::json::parse(n.out);
    EXPECT_EQ(d.at("reader"), "stream");  // no Footer: the indexed reader refuses, as it should
    EXPECT_FALSE(d.at("complete").get<bool>());
    const auto& msgs = d.at("messages");
    ASSERT_EQ(msgs.size(), ours.messages.size());
    for (std::size_t i = 0; i < msgs.size(); ++i) expect_message(msgs[i], ours.messages[i], "cut-file message " + std::to_string(i));
  }
}

INSTANTIATE_TEST_SUITE_P(Compressions, Interop, ::testing::Values("zstd", "lz4", "none"),
                         [](const ::testing::TestParamInfo<std::string>& i) { return i.param; });

}  // namespace
}  // namespace mav::mcap
