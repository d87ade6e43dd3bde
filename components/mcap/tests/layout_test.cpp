// Byte-exact layout of a tiny uncompressed file, checked field by field against the MCAP spec
// (record = opcode u8 + length u64 + content; little-endian; strings u32-length-prefixed).
#include <gtest/gtest.h>

#include <string>

#include "mav_mcap/crc32.hpp"
#include "mav_mcap/record_encoding.hpp"
#include "mav_mcap/writer.hpp"
#include "test_support.hpp"

namespace mav::mcap {
namespace {

std::string str_at(const std::vector<std::uint8_t>& f, std::size_t at) {
  const std::uint32_t n = load_le32(f.data() + at);
  return std::string(f.begin() + static_cast<long>(at) + 4, f.begin() + static_cast<long>(at) + 4 + n);
}

TEST(Layout, TinyUncompressedFileFollowsTheSpec) {
  test::TempDir dir;
  const std::string path = dir.file("tiny.mcap");
  WriterOptions o;
  o.compression = "none";
  o.library = "mav test";
  {
    Writer w(o);
    w.open(path);
    const auto s = w.add_schema("pkg/msg/T", "ros2msg", std::string_view("int8 x\n"));
    const auto c = w.add_channel(s, "/t", "cdr");
    const std::uint8_t data[] = {'h', 'i'};
    w.write_message(c, 42, 1000, 900, data);
    w.close();
  }
  const std::vector<std::uint8_t> f = test::read_bytes(path);
  ASSERT_GT(f.size(), 200u);

  // Leading magic and Header.
  EXPECT_TRUE(std::equal(kMagic.begin(), kMagic.end(), f.begin()));
  EXPECT_EQ(f[8], 0x01);
  const std::uint64_t header_len = load_le64(f.data() + 9);
  EXPECT_EQ(header_len, 4u + 4u + 4u + 8u);
  EXPECT_EQ(str_at(f, 17), "ros2");
  EXPECT_EQ(str_at(f, 25), "mav test");

  // Chunk.
  const std::size_t chunk = 17 + header_len;
  EXPECT_EQ(f[chunk], 0x06);
  const std::uint64_t chunk_len = load_le64(f.data() + chunk + 1);
  std::size_t p = chunk + 9;
  EXPECT_EQ(load_le64(f.data() + p), 1000u);      // message_start_time
  EXPECT_EQ(load_le64(f.data() + p + 8), 1000u);  // message_end_time
  const std::uint64_t uncompressed = load_le64(f.data() + p + 16);
  const std::uint32_t chunk_crc = load_le32(f.data() + p + 24);
  EXPECT_EQ(load_le32(f.data() + p + 28), 0u);  // compression "" (empty string)
  EXPECT_EQ(load_le64(f.data() + p + 32), uncompressed);  // records length == uncompressed size
  const std::size_t records = p + 40;
  EXPECT_EQ(chunk_len, 40u + uncompressed);
  EXPECT_EQ(chunk_crc, crc32(f.data() + records, uncompressed));
  // Inside: Schema, Channel, Message.
  EXPECT_EQ(f[records], 0x03);
  EXPECT_EQ(load_le16(f.data() + records + 9), 1u);  // schema id
  EXPECT_EQ(str_at(f, records + 11), "pkg/msg/T");
  const std::size_t channel = records + 9 + load_le64(f.data() + records + 1);
  EXPECT_EQ(f[channel], 0x04);
  EXPECT_EQ(load_le16(f.data() + channel + 9), 1u);   // channel id
  EXPECT_EQ(load_le16(f.data() + channel + 11), 1u);  // schema id
  EXPECT_EQ(str_at(f, channel + 13), "/t");
  const std::size_t message = channel + 9 + load_le64(f.data() + channel + 1);
  EXPECT_EQ(f[message], 0x05);
  EXPECT_EQ(load_le64(f.data() + message + 1), 22u + 2u);
  EXPECT_EQ(load_le16(f.data() + message + 9), 1u);     // channel_id
  EXPECT_EQ(load_le32(f.data() + message + 11), 42u);   // sequence
  EXPECT_EQ(load_le64(f.data() + message + 15), 1000u);  // log_time
  EXPECT_EQ(load_le64(f.data() + message + 23), 900u);   // publish_time
  EXPECT_EQ(f[message + 31], 'h');
  EXPECT_EQ(f[message + 32], 'i');
  EXPECT_EQ(message + 33, records + uncompressed);

  // Message Index right after the chunk: channel 1, one (log_time, offset-in-chunk) entry.
  const std::size_t mi = chunk + 9 + chunk_len;
  EXPECT_EQ(f[mi], 0x07);
  EXPECT_EQ(load_le64(f.data() + mi + 1), 2u + 4u + 16u);
  EXPECT_EQ(load_le16(f.data() + mi + 9), 1u);
  EXPECT_EQ(load_le32(f.data() + mi + 11), 16u);
  EXPECT_EQ(load_le64(f.data() + mi + 15), 1000u);
  EXPECT_EQ(load_le64(f.data() + mi + 23), message - records);

  // DataEnd with the CRC of every byte before it.
  const std::size_t data_end = mi + 9 + 22;
  EXPECT_EQ(f[data_end], 0x0F);
  EXPECT_EQ(load_le64(f.data() + data_end + 1), 4u);
  EXPECT_EQ(load_le32(f.data() + data_end + 9), crc32(f.data(), data_end));

  // Footer at end - 8 - 29, trailing magic.
  const std::size_t footer = f.size() - 8 - 29;
  EXPECT_TRUE(std::equal(kMagic.begin(), kMagic.end(), f.end() - 8));
  EXPECT_EQ(f[footer], 0x02);
  EXPECT_EQ(load_le64(f.data() + footer + 1), 20u);
  const std::uint64_t summary_start = load_le64(f.data() + footer + 9);
  const std::uint64_t summary_offset_start = load_le64(f.data() + footer + 17);
  const std::uint32_t summary_crc = load_le32(f.data() + footer + 25);
  EXPECT_EQ(summary_start, data_end + 13);
  EXPECT_EQ(f[summary_start], 0x03);  // summary begins with the Schema group
  EXPECT_EQ(summary_crc, crc32(f.data() + summary_start, footer + 25 - summary_start));

  // Summary Offsets: one per group, each pointing at records of its opcode.
  std::vector<std::uint8_t> groups;
  std::size_t so = summary_offset_start;
  while (so < footer) {
    ASSERT_EQ(f[so], 0x0E);
    const std::uint8_t op = f[so + 9];
    const std::uint64_t start = load_le64(f.data() + so + 10);
    const std::uint64_t len = load_le64(f.data() + so + 18);
    EXPECT_EQ(f[start], op);
    EXPECT_GT(len, 0u);
    groups.push_back(op);
    so += 9 + 17;
  }
  EXPECT_EQ(so, footer);
  EXPECT_EQ(groups, (std::vector<std::uint8_t>{0x03, 0x04, 0x0B, 0x08}));

  // The Chunk Index points at the chunk and its message index.
  std::size_t ci = summary_start;
  while (f[ci] != 0x08) ci += 9 + load_le64(f.data() + ci + 1);
  const ChunkIndex idx = decode_chunk_index(ByteSpan(f.data() + ci + 9, load_le64(f.data() + ci + 1)));
  EXPECT_EQ(idx.chunk_start_offset, chunk);
  EXPECT_EQ(idx.chunk_length, 9 + chunk_len);
  ASSERT_EQ(idx.message_index_offsets.size(), 1u);
  EXPECT_EQ(idx.message_index_offsets.at(1), mi);
  EXPECT_EQ(idx.message_index_length, 31u);
  EXPECT_EQ(idx.compression, "");
  EXPECT_EQ(idx.compressed_size, uncompressed);
  EXPECT_EQ(idx.uncompressed_size, uncompressed);

  // Statistics.
  std::size_t st = summary_start;
  while (f[st] != 0x0B) st += 9 + load_le64(f.data() + st + 1);
  const Statistics s = decode_statistics(ByteSpan(f.data() + st + 9, load_le64(f.data() + st + 1)));
  EXPECT_EQ(s.message_count, 1u);
  EXPECT_EQ(s.schema_count, 1u);
  EXPECT_EQ(s.channel_count, 1u);
  EXPECT_EQ(s.chunk_count, 1u);
  EXPECT_EQ(s.message_start_time_ns, 1000u);
  EXPECT_EQ(s.message_end_time_ns, 1000u);
  EXPECT_EQ(s.channel_message_counts.at(1), 1u);
}

}  // namespace
}  // namespace mav::mcap
