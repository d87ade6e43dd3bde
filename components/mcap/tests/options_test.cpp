#include <gtest/gtest.h>

#include <filesystem>
#include <stdexcept>
#include <string>
#include <system_error>

#include "mav_config/config.hpp"
#include "mav_mcap/reader.hpp"
#include "mav_mcap/writer.hpp"
#include "test_support.hpp"

namespace mav::mcap {
namespace {

std::string invalid_message(const WriterOptions& o) {
  try {
    o.validate();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(WriterOptions, DefaultsAreValid) {
  WriterOptions o;
  EXPECT_NO_THROW(o.validate());
  EXPECT_EQ(o.chunk_size_bytes, 1u << 20);
  EXPECT_EQ(o.compression, "zstd");
  EXPECT_EQ(o.zstd_level, 1);
  EXPECT_EQ(o.profile, "ros2");
  EXPECT_EQ(o.library.rfind("mav ", 0), 0u);
}

TEST(WriterOptions, BadValuesNameKeyAndRange) {
  WriterOptions o;
  o.chunk_size_bytes = 0;
  std::string m = invalid_message(o);
  EXPECT_NE(m.find("chunk_size_bytes"), std::string::npos) << m;
  EXPECT_NE(m.find("[1, 1073741824]"), std::string::npos) << m;
  EXPECT_NE(m.find("got 0"), std::string::npos) << m;
  EXPECT_THROW(Writer{o}, std::invalid_argument);

  o = WriterOptions{};
  o.compression = "brotli";
  m = invalid_message(o);
  EXPECT_NE(m.find("compression"), std::string::npos) << m;
  EXPECT_NE(m.find("zstd, lz4, none"), std::string::npos) << m;
  EXPECT_NE(m.find("brotli"), std::string::npos) << m;
  EXPECT_THROW(Writer{o}, std::invalid_argument);

  o = WriterOptions{};
  o.zstd_level = 0;
  m = invalid_message(o);
  EXPECT_NE(m.find("zstd_level"), std::string::npos) << m;
  EXPECT_NE(m.find("[1, 19]"), std::string::npos) << m;
}

TEST(WriterOptions, FromConfig) {
  const auto node = config::Node::from_string("chunk_size_bytes: 4096\ncompression: lz4\nzstd_level: 3\n", "rec.yaml");
  const WriterOptions o = WriterOptions::from_config(node);
  EXPECT_EQ(o.chunk_size_bytes, 4096u);
  EXPECT_EQ(o.compression, "lz4");
  EXPECT_EQ(o.zstd_level, 3);
  EXPECT_THROW(WriterOptions::from_config(config::Node::from_string("compression: bz2\n", "rec.yaml")),
               config::ConfigError);
  EXPECT_THROW(WriterOptions::from_config(config::Node::from_string("chunk_size_bytes: 0\n", "rec.yaml")),
               config::ConfigError);
  EXPECT_THROW(WriterOptions::from_config(config::Node::from_string("chunk_sise_bytes: 10\n", "rec.yaml")),
               config::ConfigError);
}

TEST(Writer, MisuseIsRefusedClearly) {
  test::TempDir dir;
  Writer w;
  EXPECT_THROW(w.add_schema("x", "ros2msg", std::string_view("")), std::logic_error);  // not open
  try {
    w.open(dir.file("no/such/dir/x.mcap"));
    FAIL() << "open of a missing directory succeeded";
  } catch (const std::system_error& e) {
    EXPECT_NE(std::string(e.what()).find("no/such/dir/x.mcap"), std::string::npos) << e.what();
  }
  w.open(dir.file("x.mcap"));
  EXPECT_THROW(w.add_channel(5, "/t"), std::invalid_argument);
  const std::uint8_t byte = 1;
  try {
    w.write_message(3, 0, 1, 1, {&byte, 1});
    FAIL() << "write on an unknown channel succeeded";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("channel id 3"), std::string::npos) << e.what();
  }
  EXPECT_THROW(w.open(dir.file("y.mcap")), std::logic_error);
  w.close();
  w.close();  // idempotent
}

TEST(Writer, WriteFailureNamesFileAndOperation) {
  if (!std::filesystem::exists("/dev/full")) GTEST_SKIP() << "no /dev/full on this machine";
  Writer w;
  try {
    w.open("/dev/full");  // every write fails with ENOSPC
    FAIL() << "writing to /dev/full succeeded";
  } catch (const std::system_error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("'/dev/full'"), std::string::npos) << m;
    EXPECT_NE(m.find("write magic and Header"), std::string::npos) << m;
  }
  EXPECT_FALSE(w.is_open());
}

TEST(Reader, NotAnMcapFileIsReportedAtOffsetZero) {
  test::TempDir dir;
  const std::string path = dir.file("x.txt");
  const std::string text = "hello, this is not a recording";
  test::write_bytes(path, reinterpret_cast<const std::uint8_t*>(text.data()), text.size());
  Reader r;
  try {
    r.open(path);
    FAIL() << "opened a text file";
  } catch (const ReadError& e) {
    EXPECT_EQ(e.kind(), ReadErrorKind::kBadMagic);
    EXPECT_EQ(e.offset(), 0u);
    EXPECT_NE(std::string(e.what()).find("offset 0: expected MCAP magic"), std::string::npos) << e.what();
  }
  try {
    r.open(dir.file("missing.mcap"));
    FAIL() << "opened a missing file";
  } catch (const std::system_error& e) {
    EXPECT_NE(std::string(e.what()).find("missing.mcap"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace mav::mcap
