// A recording cut at any byte (SIGKILL, full disk) is readable up to its last complete chunk:
// the reader never crashes, reports where the file breaks off, and delivers exactly the
// messages of the chunks that lie wholly before the cut.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <map>
#include <string>

#include "mav_mcap/reader.hpp"
#include "test_support.hpp"

namespace mav::mcap {
namespace {

struct Reference {
  std::vector<std::uint8_t> bytes;
  std::vector<test::TestMessage> messages;  // file order
  std::vector<std::uint64_t> chunk_end;     // per message: end offset of its chunk record
};

Reference make_reference(const test::TempDir& dir, const std::string& compression, int n) {
  const std::string path = dir.file("full_" + compression + ".mcap");
  WriterOptions o;
  o.compression = compression;
  o.chunk_size_bytes = 8 * 1024;
  test::write_recording(path, o, n, 11);
  Reader r;
  r.open(path);
  std::map<std::uint64_t, std::uint64_t> end_of;
  for (const auto& ci : r.chunk_indexes()) end_of[ci.chunk_start_offset] = ci.chunk_start_offset + ci.chunk_length;
  EXPECT_GT(end_of.size(), 8u);
  const test::ReadBack b = test::read_back(r);
  EXPECT_TRUE(b.issues.empty());
  Reference ref;
  ref.bytes = test::read_bytes(path);
  ref.messages = b.messages;
  for (const std::uint64_t off : b.chunk_offsets) ref.chunk_end.push_back(end_of.at(off));
  return ref;
}

void check_cuts(const std::string& compression, int n, std::size_t step, bool also_log_time) {
  test::TempDir dir;
  const Reference ref = make_reference(dir, compression, n);
  const std::string cut_path = dir.file("cut.mcap");
  std::size_t checked = 0;
  for (std::size_t cut = 0; cut < ref.bytes.size(); cut += step) {
    SCOPED_TRACE("compression " + compression + ", cut at " + std::to_string(cut) + " of " +
                 std::to_string(ref.bytes.size()));
    test::write_bytes(cut_path, ref.bytes.data(), cut);
    std::size_t expected = 0;
    while (expected < ref.messages.size() && ref.chunk_end[expected] <= cut) ++expected;

    Reader r;
    try {
      r.open(cut_path);
    } catch (const ReadError& e) {
      // Only a cut inside the leading magic makes the file unrecognisable.
      EXPECT_LT(cut, 8u) << e.what();
      EXPECT_EQ(e.offset(), 0u);
      EXPECT_EQ(expected, 0u);
      continue;
    }
    EXPECT_FALSE(r.has_summary());
    const test::ReadBack b = test::read_back(r);
    ASSERT_EQ(b.messages.size(), expected);
    for (std::size_t i = 0; i < expected; ++i) ASSERT_TRUE(test::same(b.messages[i], ref.messages[i])) << "message " << i;
    ASSERT_FALSE(b.issues.empty());
    // The reported spot is at or before the cut, and says what was expected there.
    EXPECT_LE(b.issues.back().offset(), cut);
    EXPECT_EQ(b.issues.back().kind(), ReadErrorKind::kTruncated) << b.issues.back().what();
    EXPECT_EQ(std::string(b.issues.back().what()).rfind("offset " + std::to_string(b.issues.back().offset()) + ": ", 0), 0u);

    if (also_log_time && checked % 3 == 0) {  // a third of the cuts: keeps the test fast
      const test::ReadBack t = test::read_back(r, ReadOrder::kLogTime);
      EXPECT_EQ(t.messages.size(), expected);
      EXPECT_FALSE(t.issues.empty());
      EXPECT_EQ(r.info().message_count, expected);
    }
    ++checked;
  }
  EXPECT_GT(checked, 20u);
}

TEST(Truncation, EveryNinetySeventhByteZstd) { check_cuts("zstd", 300, 97, /*also_log_time=*/true); }
TEST(Truncation, CutsLz4) { check_cuts("lz4", 300, 193, true); }
TEST(Truncation, CutsUncompressed) { check_cuts("none", 300, 211, false); }

TEST(Truncation, CutMidChunkReportsTheChunkRunningPastTheEnd) {
  test::TempDir dir;
  const Reference ref = make_reference(dir, "zstd", 300);
  Reader full;
  full.open(dir.file("full_zstd.mcap"));
  const ChunkIndex& ci = full.chunk_indexes().at(3);
  const std::size_t cut = ci.chunk_start_offset + ci.chunk_length / 2;
  test::write_bytes(dir.file("cut.mcap"), ref.bytes.data(), cut);
  Reader r;
  r.open(dir.file("cut.mcap"));
  ASSERT_FALSE(r.open_issues().empty());
  EXPECT_EQ(r.open_issues().front().kind(), ReadErrorKind::kTruncated);
  const test::ReadBack b = test::read_back(r);
  ASSERT_EQ(b.issues.size(), 1u);
  const ReadError& e = b.issues.front();
  EXPECT_EQ(e.offset(), ci.chunk_start_offset);
  const std::string expect = "offset " + std::to_string(ci.chunk_start_offset) + ": Chunk record of " +
                             std::to_string(ci.chunk_length - 9) + " bytes runs past the end of the file (" +
                             std::to_string(cut - ci.chunk_start_offset - 9) + " bytes left)";
  EXPECT_EQ(std::string(e.what()), expect);
}

// The real thing: a recorder process SIGKILLed mid-recording. The child writes deterministic
// messages, reports over a pipe each time a chunk is finished, and after the 5th chunk writes a
// few more messages (still in its chunk buffer) and waits to be killed. The file must then hold
// exactly the messages of the 5 finished chunks.
test::TestMessage killed_message(std::uint32_t i) {
  test::TestMessage m;
  m.channel_id = 1;
  m.sequence = i;
  m.log_time_ns = 1000 + 10ull * i;
  m.publish_time_ns = m.log_time_ns;
  m.data.assign(700 + i % 300, static_cast<std::uint8_t>(i * 13));
  return m;
}

TEST(Truncation, RecorderKilledMidFlightKeepsEveryFinishedChunk) {
  test::TempDir dir;
  const std::string path = dir.file("killed.mcap");
  int fds[2];
  ASSERT_EQ(::pipe(fds), 0);
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    ::close(fds[0]);
    try {
      WriterOptions o;
      o.chunk_size_bytes = 16 * 1024;
      Writer w(o);
      w.open(path);
      const std::uint16_t ch = w.add_channel(0, "/t", "cdr");
      std::uint64_t chunks = 0;
      for (std::uint32_t i = 0;; ++i) {
        const test::TestMessage m = killed_message(i);
        w.write_message(ch, m.sequence, m.log_time_ns, m.publish_time_ns, m.data);
        if (w.stats().chunk_count > chunks) {
          chunks = w.stats().chunk_count;
          const std::uint64_t done = i + 1;  // messages in finished chunks
          if (::write(fds[1], &done, sizeof(done)) != sizeof(done)) ::_exit(3);
          if (chunks == 5) {
            for (std::uint32_t k = 1; k <= 3; ++k) {
              const test::TestMessage extra = killed_message(i + k);
              w.write_message(ch, extra.sequence, extra.log_time_ns, extra.publish_time_ns, extra.data);
            }
            for (;;) ::pause();
          }
        }
      }
    } catch (...) {
      ::_exit(2);
    }
  }
  ::close(fds[1]);
  std::uint64_t done = 0, reports = 0, v = 0;
  while (reports < 5 && ::read(fds[0], &v, sizeof(v)) == sizeof(v)) {
    done = v;
    ++reports;
  }
  ::close(fds[0]);
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_EQ(reports, 5u);
  ASSERT_TRUE(WIFSIGNALED(status));

  Reader r;
  r.open(path);
  EXPECT_FALSE(r.has_summary());
  const test::ReadBack b = test::read_back(r);
  ASSERT_EQ(b.messages.size(), done);
  for (std::uint32_t i = 0; i < done; ++i) ASSERT_TRUE(test::same(b.messages[i], killed_message(i))) << i;
  ASSERT_EQ(b.issues.size(), 1u);
  EXPECT_EQ(b.issues[0].kind(), ReadErrorKind::kTruncated);
  EXPECT_EQ(b.issues[0].offset(), r.file_size());  // the file ends cleanly after the 5th chunk's indexes
  const FileInfo fi = r.info();
  EXPECT_EQ(fi.chunk_count, 5u);
  EXPECT_EQ(fi.message_count, done);
}

}  // namespace
}  // namespace mav::mcap
