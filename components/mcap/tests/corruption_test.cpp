// Damaged bytes: the chunk that holds them is skipped with an error naming its offset; every
// other chunk is still delivered, in both orders.
#include <gtest/gtest.h>

#include <random>
#include <string>

#include "mav_mcap/reader.hpp"
#include "mav_mcap/record_encoding.hpp"
#include "test_support.hpp"

namespace mav::mcap {
namespace {

struct Damaged {
  std::vector<test::TestMessage> expected;  // all messages except the damaged chunk's
  std::uint64_t chunk_offset = 0;
};

// Writes a recording, flips one byte inside the records of chunk `k`, returns what must survive.
Damaged damage_chunk(const test::TempDir& dir, const std::string& compression, std::size_t k, const std::string& out) {
  const std::string path = dir.file("good.mcap");
  WriterOptions o;
  o.compression = compression;
  o.chunk_size_bytes = 8 * 1024;
  test::write_recording(path, o, 400, 5);
  Reader r;
  r.open(path);
  const test::ReadBack b = test::read_back(r);
  const ChunkIndex& ci = r.chunk_indexes().at(k);
  Damaged d;
  d.chunk_offset = ci.chunk_start_offset;
  for (std::size_t i = 0; i < b.messages.size(); ++i)
    if (b.chunk_offsets[i] != ci.chunk_start_offset) d.expected.push_back(b.messages[i]);
  EXPECT_LT(d.expected.size(), b.messages.size());
  std::vector<std::uint8_t> bytes = test::read_bytes(path);
  // Records start after the 9-byte prefix and 8+8+8+4 + (4 + len) + 8 header bytes.
  const std::size_t records = ci.chunk_start_offset + 9 + 40 + ci.compression.size();
  bytes[records + ci.compressed_size / 2] ^= 0x5A;
  test::write_bytes(out, bytes.data(), bytes.size());
  return d;
}

void expect_survivors(const test::ReadBack& b, const Damaged& d) {
  ASSERT_EQ(b.messages.size(), d.expected.size());
  for (std::size_t i = 0; i < d.expected.size(); ++i) ASSERT_TRUE(test::same(b.messages[i], d.expected[i])) << i;
}

TEST(Corruption, UncompressedChunkFailsItsCrcAndOtherChunksSurvive) {
  test::TempDir dir;
  const std::string bad = dir.file("bad.mcap");
  const Damaged d = damage_chunk(dir, "none", 4, bad);
  Reader r;
  r.open(bad);
  EXPECT_TRUE(r.has_summary());  // the summary itself is intact
  const test::ReadBack b = test::read_back(r);
  expect_survivors(b, d);
  ASSERT_EQ(b.issues.size(), 1u);  // the data-section CRC is not reported on top
  EXPECT_EQ(b.issues[0].kind(), ReadErrorKind::kCrcMismatch);
  EXPECT_EQ(b.issues[0].offset(), d.chunk_offset);
  EXPECT_NE(std::string(b.issues[0].what()).find("Chunk CRC mismatch"), std::string::npos) << b.issues[0].what();

  // Log-time order over the index skips the same chunk.
  const test::ReadBack t = test::read_back(r, ReadOrder::kLogTime);
  EXPECT_EQ(t.messages.size(), d.expected.size());
  ASSERT_EQ(t.issues.size(), 1u);
  EXPECT_EQ(t.issues[0].offset(), d.chunk_offset);

  // Strict use: the first issue as an exception.
  const ReadReport rep = r.read_all([](const MessageView&) {});
  EXPECT_FALSE(rep.ok());
  EXPECT_THROW(rep.throw_if_error(), ReadError);
}

TEST(Corruption, CompressedChunksAreSkippedWithTheirOffset) {
  for (const std::string c : {"zstd", "lz4"}) {
    SCOPED_TRACE(c);
    test::TempDir dir;
    const std::string bad = dir.file("bad.mcap");
    const Damaged d = damage_chunk(dir, c, 2, bad);
    Reader r;
    r.open(bad);
    const test::ReadBack b = test::read_back(r);
    expect_survivors(b, d);
    ASSERT_EQ(b.issues.size(), 1u);
    EXPECT_EQ(b.issues[0].offset(), d.chunk_offset);
    // Either the decompressor notices or the CRC does; both name the chunk.
    EXPECT_TRUE(b.issues[0].kind() == ReadErrorKind::kCrcMismatch || b.issues[0].kind() == ReadErrorKind::kMalformed)
        << b.issues[0].what();
  }
}

TEST(Corruption, DamagedSummaryFallsBackToTheLinearScan) {
  test::TempDir dir;
  const std::string path = dir.file("good.mcap");
  WriterOptions o;
  o.chunk_size_bytes = 8 * 1024;
  const test::TestRecording rec = test::write_recording(path, o, 300);
  std::vector<std::uint8_t> bytes = test::read_bytes(path);
  const std::uint64_t summary_start = load_le64(bytes.data() + bytes.size() - 8 - 29 + 9);
  bytes[summary_start + 20] ^= 0x01;  // inside the first summary Schema record
  test::write_bytes(dir.file("bad.mcap"), bytes.data(), bytes.size());
  Reader r;
  r.open(dir.file("bad.mcap"));
  EXPECT_FALSE(r.has_summary());
  ASSERT_FALSE(r.open_issues().empty());
  EXPECT_EQ(r.open_issues()[0].kind(), ReadErrorKind::kCrcMismatch);
  EXPECT_EQ(r.open_issues()[0].offset(), summary_start);
  const test::ReadBack b = test::read_back(r);
  EXPECT_TRUE(b.issues.empty()) << b.issues.front().what();
  ASSERT_EQ(b.messages.size(), rec.messages.size());
  EXPECT_EQ(r.info().message_count, rec.messages.size());
}

TEST(Corruption, HugeLengthFieldIsReportedNotAllocated) {
  test::TempDir dir;
  const std::string path = dir.file("good.mcap");
  WriterOptions o;
  o.chunk_size_bytes = 8 * 1024;
  test::write_recording(path, o, 300);
  Reader good;
  good.open(path);
  const ChunkIndex ci = good.chunk_indexes().at(2);
  std::size_t before = 0;
  {
    const test::ReadBack b = test::read_back(good);
    for (std::uint64_t off : b.chunk_offsets) before += off < ci.chunk_start_offset;
  }
  std::vector<std::uint8_t> bytes = test::read_bytes(path);
  bytes[ci.chunk_start_offset + 8] = 0x7F;  // length's top byte: ~9e18 bytes
  test::write_bytes(dir.file("bad.mcap"), bytes.data(), bytes.size());
  Reader r;
  r.open(dir.file("bad.mcap"));
  const test::ReadBack b = test::read_back(r);
  EXPECT_EQ(b.messages.size(), before);  // the scan cannot frame anything after the bad length
  ASSERT_EQ(b.issues.size(), 1u);
  EXPECT_EQ(b.issues[0].offset(), ci.chunk_start_offset);
  EXPECT_NE(std::string(b.issues[0].what()).find("runs past the end of the file"), std::string::npos);
}

// Seeded random damage anywhere (header, chunks, indexes, summary, footer): the reader never
// crashes, and in file order it either reports a problem or delivers every message intact (the
// chunk, data-section and summary CRCs cover every byte).
TEST(Corruption, RandomByteDamageIsAlwaysDetectedOrHarmless) {
  test::TempDir dir;
  const std::string path = dir.file("good.mcap");
  WriterOptions o;
  o.chunk_size_bytes = 8 * 1024;
  const test::TestRecording rec = test::write_recording(path, o, 200, 9);
  const std::vector<std::uint8_t> good = test::read_bytes(path);
  std::mt19937 rng(2024);
  const std::string bad = dir.file("bad.mcap");
  int reported = 0;
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<std::uint8_t> bytes = good;
    const int flips = 1 + static_cast<int>(rng() % 4);
    for (int k = 0; k < flips; ++k) bytes[rng() % bytes.size()] ^= static_cast<std::uint8_t>(1 + rng() % 255);
    test::write_bytes(bad, bytes.data(), bytes.size());
    SCOPED_TRACE("trial " + std::to_string(trial));
    Reader r;
    try {
      r.open(bad);
    } catch (const ReadError& e) {
      EXPECT_EQ(e.offset(), 0u);  // only the leading magic makes it unreadable
      ++reported;
      continue;
    }
    const test::ReadBack b = test::read_back(r, ReadOrder::kFile);
    if (b.issues.empty() && r.open_issues().empty()) {
      ASSERT_EQ(b.messages.size(), rec.messages.size());
      for (std::size_t i = 0; i < b.messages.size(); ++i) ASSERT_TRUE(test::same(b.messages[i], rec.messages[i])) << i;
    } else {
      ++reported;
    }
    (void)test::read_back(r, ReadOrder::kLogTime);  // must not crash either
    (void)r.info();
  }
  EXPECT_GT(reported, 150);
}

}  // namespace
}  // namespace mav::mcap
