#pragma once
// Shared by the mcap tests: a scratch directory, whole-file I/O and a deterministic recording
// (3 channels on 2 schemas, camera-like large messages among small ones).
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "mav_mcap/reader.hpp"
#include "mav_mcap/writer.hpp"

namespace mav::mcap::test {

class TempDir {
 public:
  TempDir() {
    const char* base = std::getenv("TMPDIR");
    std::string tmpl = std::string(base && *base ? base : "/tmp") + "/mav_mcap_test_XXXXXX";
    if (!::mkdtemp(tmpl.data())) throw std::runtime_error("mkdtemp failed for " + tmpl);
    path_ = tmpl;
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  std::string file(const std::string& name) const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
};

inline std::vector<std::uint8_t> read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::vector<std::uint8_t>((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

inline void write_bytes(const std::string& path, const std::uint8_t* data, std::size_t size) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  if (!out) throw std::runtime_error("cannot write " + path);
}

struct TestMessage {
  std::uint16_t channel_id = 0;
  std::uint32_t sequence = 0;
  std::uint64_t log_time_ns = 0;
  std::uint64_t publish_time_ns = 0;
  std::vector<std::uint8_t> data;
};

struct TestRecording {
  std::vector<TestMessage> messages;  // in write (file) order
  std::uint16_t schema_image = 0, schema_small = 0;
  std::uint16_t ch_camera = 0, ch_imu = 0, ch_state = 0;
};

inline const std::string kImageSchemaText = "uint32 height\nuint32 width\nstring encoding\nuint8[] data\n";
inline const std::string kSmallSchemaText = "int64 t_ns\nfloat64[3] vel_b_mps\nfloat64 yaw_rad\n";

/// Writes `n` messages: every 10th on /camera (1.5-6 kB, image-like), the rest alternating
/// /imu and /state (40-200 B). Log times rise by 1 ms with a seeded jitter of up to +-3 ms on
/// /imu, so log-time order differs from file order. Content is deterministic for `seed`.
inline TestRecording write_recording(const std::string& path, const WriterOptions& options, int n,
                                     std::uint32_t seed = 7) {
  Writer w(options);
  w.open(path);
  TestRecording r;
  r.schema_image = w.add_schema("mav_msgs/msg/Image", "ros2msg", kImageSchemaText);
  r.schema_small = w.add_schema("mav_msgs/msg/State", "ros2msg", kSmallSchemaText);
  r.ch_camera = w.add_channel(r.schema_image, "/camera/front", "cdr", {{"offered_qos_profiles", "- history: 1"}});
  r.ch_imu = w.add_channel(r.schema_small, "/imu", "cdr");
  r.ch_state = w.add_channel(r.schema_small, "/state", "cdr", {{"a", "1"}, {"b", ""}});
  std::mt19937 rng(seed);
  std::uint32_t seq[4] = {0, 0, 0, 0};
  for (int i = 0; i < n; ++i) {
    TestMessage m;
    std::size_t size = 0;
    if (i % 10 == 0) {
      m.channel_id = r.ch_camera;
      size = 1500 + rng() % 4500;
    } else {
      m.channel_id = (i % 2) ? r.ch_imu : r.ch_state;
      size = 40 + rng() % 160;
    }
    m.sequence = seq[m.channel_id]++;
    const std::int64_t jitter = m.channel_id == r.ch_imu ? static_cast<std::int64_t>(rng() % 7) - 3 : 0;
    m.log_time_ns = static_cast<std::uint64_t>(1'700'000'000'000'000'000LL + (i + 10) * 1'000'000LL + jitter * 1'000'000LL);
    m.publish_time_ns = m.log_time_ns - 250'000 - rng() % 1000;
    m.data.resize(size);
    // Smooth ramp plus noise: compressible like an image, never constant.
    for (std::size_t k = 0; k < size; ++k) m.data[k] = static_cast<std::uint8_t>((k / 7 + i) + (rng() % 5));
    w.write_message(m.channel_id, m.sequence, m.log_time_ns, m.publish_time_ns, m.data);
    r.messages.push_back(std::move(m));
  }
  w.close();
  return r;
}

struct ReadBack {
  std::vector<TestMessage> messages;
  std::vector<std::uint64_t> chunk_offsets;  // per message
  std::vector<ReadError> issues;
};

inline ReadBack read_back(const Reader& reader, ReadOrder order = ReadOrder::kFile) {
  ReadBack b;
  MessageCursor c = reader.messages(order);
  while (const MessageView* v = c.next()) {
    TestMessage m;
    m.channel_id = v->channel->id;
    m.sequence = v->sequence;
    m.log_time_ns = v->log_time_ns;
    m.publish_time_ns = v->publish_time_ns;
    m.data.assign(v->data.begin(), v->data.end());
    b.messages.push_back(std::move(m));
    b.chunk_offsets.push_back(v->chunk_offset);
  }
  b.issues = c.issues();
  return b;
}

inline bool same(const TestMessage& a, const TestMessage& b) {
  return a.channel_id == b.channel_id && a.sequence == b.sequence && a.log_time_ns == b.log_time_ns &&
         a.publish_time_ns == b.publish_time_ns && a.data == b.data;
}

}  // namespace mav::mcap::test
