#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "mav_mcap/reader.hpp"
#include "mav_mcap/writer.hpp"
#include "test_support.hpp"

namespace mav::mcap {
namespace {

class RoundTrip : public ::testing::TestWithParam<std::string> {};

TEST_P(RoundTrip, EveryByteStampSequenceSchemaAndChannelComesBack) {
  test::TempDir dir;
  const std::string path = dir.file("rt.mcap");
  WriterOptions o;
  o.compression = GetParam();
  o.chunk_size_bytes = 16 * 1024;  // many chunks
  constexpr int kN = 900;
  const test::TestRecording rec = test::write_recording(path, o, kN);

  Reader r;
  r.open(path);
  EXPECT_TRUE(r.has_summary());
  EXPECT_TRUE(r.open_issues().empty()) << r.open_issues().front().what();
  EXPECT_EQ(r.header().profile, "ros2");
  EXPECT_EQ(r.header().library, default_library_name());

  // Schemas and channels from the summary, exactly as registered.
  ASSERT_EQ(r.schemas().size(), 2u);
  const Schema& img = r.schemas().at(rec.schema_image);
  EXPECT_EQ(img.name, "mav_msgs/msg/Image");
  EXPECT_EQ(img.encoding, "ros2msg");
  EXPECT_EQ(std::string(img.data.begin(), img.data.end()), test::kImageSchemaText);
  EXPECT_EQ(std::string(r.schemas().at(rec.schema_small).data.begin(), r.schemas().at(rec.schema_small).data.end()),
            test::kSmallSchemaText);
  ASSERT_EQ(r.channels().size(), 3u);
  const Channel& cam = r.channels().at(rec.ch_camera);
  EXPECT_EQ(cam.topic, "/camera/front");
  EXPECT_EQ(cam.schema_id, rec.schema_image);
  EXPECT_EQ(cam.message_encoding, "cdr");
  EXPECT_EQ(cam.metadata.at("offered_qos_profiles"), "- history: 1");
  EXPECT_EQ(r.channels().at(rec.ch_state).metadata.size(), 2u);
  EXPECT_EQ(r.channels().at(rec.ch_imu).schema_id, rec.schema_small);

  // File order: everything, byte for byte, with the right schema attached.
  test::ReadBack b = test::read_back(r, ReadOrder::kFile);
  EXPECT_TRUE(b.issues.empty()) << b.issues.front().what();
  ASSERT_EQ(b.messages.size(), rec.messages.size());
  for (std::size_t i = 0; i < rec.messages.size(); ++i)
    ASSERT_TRUE(test::same(b.messages[i], rec.messages[i])) << "message " << i;
  {
    MessageCursor c = r.messages();
    while (const MessageView* v = c.next()) {
      ASSERT_NE(v->schema, nullptr);
      EXPECT_EQ(v->schema->id, v->channel->schema_id);
    }
  }

  // Log-time order: a stable sort of the file order by log_time.
  std::vector<test::TestMessage> sorted = rec.messages;
  std::stable_sort(sorted.begin(), sorted.end(),
                   [](const auto& a, const auto& c) { return a.log_time_ns < c.log_time_ns; });
  ASSERT_FALSE(std::equal(sorted.begin(), sorted.end(), rec.messages.begin(), test::same));  // jitter took effect
  b = test::read_back(r, ReadOrder::kLogTime);
  EXPECT_TRUE(b.issues.empty());
  ASSERT_EQ(b.messages.size(), sorted.size());
  for (std::size_t i = 0; i < sorted.size(); ++i) ASSERT_TRUE(test::same(b.messages[i], sorted[i])) << "message " << i;

  // info(): counts per channel, times, chunks.
  const FileInfo fi = r.info();
  EXPECT_TRUE(fi.from_summary);
  EXPECT_EQ(fi.message_count, static_cast<std::uint64_t>(kN));
  ASSERT_EQ(fi.channels.size(), 3u);
  std::uint64_t n_cam = 0, n_imu = 0, n_state = 0;
  std::uint64_t t0 = UINT64_MAX, t1 = 0;
  for (const auto& m : rec.messages) {
    n_cam += m.channel_id == rec.ch_camera;
    n_imu += m.channel_id == rec.ch_imu;
    n_state += m.channel_id == rec.ch_state;
    t0 = std::min(t0, m.log_time_ns);
    t1 = std::max(t1, m.log_time_ns);
  }
  EXPECT_EQ(fi.channels[0].topic, "/camera/front");
  EXPECT_EQ(fi.channels[0].schema_name, "mav_msgs/msg/Image");
  EXPECT_EQ(fi.channels[0].message_count, n_cam);
  EXPECT_EQ(fi.channels[1].message_count, n_imu);
  EXPECT_EQ(fi.channels[2].message_count, n_state);
  EXPECT_EQ(fi.start_time_ns, t0);
  EXPECT_EQ(fi.end_time_ns, t1);
  EXPECT_EQ(fi.duration_ns, t1 - t0);
  EXPECT_GT(fi.chunk_count, 10u);
  EXPECT_EQ(fi.chunk_count, r.chunk_indexes().size());
  const std::string label = GetParam();
  EXPECT_EQ(fi.chunks_by_compression.size(), 1u);
  EXPECT_EQ(fi.chunks_by_compression.at(label), fi.chunk_count);
  const std::string text = format_info(fi);
  EXPECT_NE(text.find("Topic: /imu | Type: mav_msgs/msg/State | Count: " + std::to_string(n_imu)), std::string::npos)
      << text;

  // The same counts from a linear scan (as for a file without summary).
  const std::vector<std::uint8_t> bytes = test::read_bytes(path);
  const std::string cut = dir.file("nosummary.mcap");
  test::write_bytes(cut, bytes.data(), bytes.size() - 1);  // trailing magic damaged
  Reader rc;
  rc.open(cut);
  EXPECT_FALSE(rc.has_summary());
  const FileInfo fc = rc.info();
  EXPECT_FALSE(fc.from_summary);
  EXPECT_EQ(fc.message_count, static_cast<std::uint64_t>(kN));
  EXPECT_EQ(fc.chunk_count, fi.chunk_count);
  EXPECT_EQ(fc.start_time_ns, t0);
  EXPECT_EQ(fc.end_time_ns, t1);
  ASSERT_EQ(fc.channels.size(), 3u);
  EXPECT_EQ(fc.channels[1].message_count, n_imu);
  EXPECT_FALSE(fc.issues.empty());  // the missing trailing magic is reported
  // Log-time order without summary (header-only prescan) gives the same order.
  b = test::read_back(rc, ReadOrder::kLogTime);
  ASSERT_EQ(b.messages.size(), sorted.size());
  for (std::size_t i = 0; i < sorted.size(); ++i) ASSERT_TRUE(test::same(b.messages[i], sorted[i])) << "message " << i;
}

INSTANTIATE_TEST_SUITE_P(Compressions, RoundTrip, ::testing::Values("zstd", "lz4", "none"));

TEST(RoundTripEdge, EmptyFileAndEmptyMessagesAndOneHugeMessage) {
  test::TempDir dir;
  // No messages at all.
  {
    Writer w;
    w.open(dir.file("empty.mcap"));
    w.add_channel(0, "/nothing", "cdr");
    w.close();
    Reader r;
    r.open(dir.file("empty.mcap"));
    EXPECT_TRUE(r.has_summary());
    test::ReadBack b = test::read_back(r);
    EXPECT_TRUE(b.messages.empty());
    EXPECT_TRUE(b.issues.empty()) << b.issues.front().what();
    EXPECT_EQ(r.info().message_count, 0u);
    EXPECT_EQ(r.info().channels.size(), 1u);
    EXPECT_TRUE(test::read_back(r, ReadOrder::kLogTime).messages.empty());
  }
  // A zero-length message, a schema-less channel, and a message bigger than the chunk size.
  {
    WriterOptions o;
    o.chunk_size_bytes = 1000;
    Writer w(o);
    w.open(dir.file("edge.mcap"));
    const auto ch = w.add_channel(0, "/raw", "cdr");
    std::vector<std::uint8_t> big(50'000);
    for (std::size_t i = 0; i < big.size(); ++i) big[i] = static_cast<std::uint8_t>(i * 31);
    w.write_message(ch, 0, 5, 5, {});
    w.write_message(ch, 1, 6, 6, big);
    w.write_message(ch, 2, 7, 7, {});
    w.close();
    Reader r;
    r.open(dir.file("edge.mcap"));
    test::ReadBack b = test::read_back(r);
    ASSERT_EQ(b.messages.size(), 3u);
    EXPECT_TRUE(b.messages[0].data.empty());
    EXPECT_EQ(b.messages[1].data, big);
    EXPECT_EQ(b.messages[2].sequence, 2u);
    EXPECT_EQ(r.chunk_indexes().size(), 2u);  // the big message closed the first chunk
    MessageCursor c = r.messages();
    const MessageView* v = c.next();
    ASSERT_NE(v, nullptr);
    EXPECT_EQ(v->schema, nullptr);
  }
}

}  // namespace
}  // namespace mav::mcap
