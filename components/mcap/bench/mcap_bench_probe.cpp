// mcap_bench_probe: what recording costs. Writes N seconds (default 60) of a synthetic flight
// recording: 15 Hz 640x480 mono8 frames (~300 kB, a smooth moving pattern with seeded sensor
// noise) + 200 Hz 200-byte messages, once with zstd and once with lz4, and prints the writer's
// CPU time per second of recording (CLOCK_THREAD_CPUTIME_ID around the Writer calls only; the
// synthetic data is generated outside the timed region) and the file size.
//
//   mcap_bench_probe [--seconds S] [--dir DIR] [--keep]
#include <time.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "mav_mcap/writer.hpp"

namespace {

double thread_cpu_s() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + ts.tv_nsec * 1e-9;
}
double wall_s() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<double>(ts.tv_sec) + ts.tv_nsec * 1e-9;
}

constexpr int kWidth = 640, kHeight = 480;

// A forest-like frame: vertical trunks (sinusoids in x), a sky-to-ground gradient, shifted by
// the frame index as if flying, plus +-2 levels of seeded sensor noise.
void make_frame(int index, const std::vector<std::uint8_t>& noise, std::vector<std::uint8_t>& frame) {
  frame.resize(static_cast<std::size_t>(kWidth) * kHeight);
  const double shift = index * 3.0;
  std::vector<double> column(kWidth);
  for (int x = 0; x < kWidth; ++x) {
    const double u = (x + shift) * 0.031;
    column[x] = 40.0 * std::sin(u) + 25.0 * std::sin(2.7 * u + 1.0) + 15.0 * std::sin(0.37 * u);
  }
  const std::size_t n0 = (static_cast<std::size_t>(index) * 7919u) % (noise.size() - frame.size());
  for (int y = 0; y < kHeight; ++y) {
    const double row = 60.0 + 100.0 * y / kHeight;
    std::uint8_t* out = frame.data() + static_cast<std::size_t>(y) * kWidth;
    const std::uint8_t* nz = noise.data() + n0 + static_cast<std::size_t>(y) * kWidth;
    for (int x = 0; x < kWidth; ++x) {
      const double v = row + column[x] + (static_cast<int>(nz[x] % 5) - 2);
      out[x] = static_cast<std::uint8_t>(v < 0 ? 0 : v > 255 ? 255 : v);
    }
  }
}

struct Result {
  double cpu_s = 0, wall_s = 0;
  std::uint64_t file_bytes = 0, raw_bytes = 0, messages = 0, chunks = 0;
};

Result run(const std::string& compression, double seconds, const std::string& path) {
  mav::mcap::WriterOptions o;
  o.compression = compression;
  std::mt19937 rng(12345);
  std::vector<std::uint8_t> noise(4u << 20);
  for (auto& b : noise) b = static_cast<std::uint8_t>(rng());
  std::vector<std::uint8_t> frame, small(200);

  Result r;
  double t0 = thread_cpu_s(), w0 = wall_s();
  mav::mcap::Writer w(o);
  w.open(path);
  const auto s_img = w.add_schema("mav_msgs/msg/Image", "ros2msg", std::string_view("uint8[] data\n"));
  const auto s_imu = w.add_schema("mav_msgs/msg/Imu", "ros2msg", std::string_view("float64[25] values\n"));
  const auto ch_img = w.add_channel(s_img, "/camera/front", "cdr");
  const auto ch_imu = w.add_channel(s_imu, "/imu", "cdr");
  r.cpu_s += thread_cpu_s() - t0;
  r.wall_s += wall_s() - w0;

  const std::uint64_t start_ns = 1'700'000'000'000'000'000ull;
  const std::uint64_t end_ns = start_ns + static_cast<std::uint64_t>(seconds * 1e9);
  std::uint64_t next_img = start_ns, next_imu = start_ns;
  std::uint32_t seq_img = 0, seq_imu = 0;
  while (next_img < end_ns || next_imu < end_ns) {
    const bool image = next_img <= next_imu && next_img < end_ns;
    const std::uint64_t t = image ? next_img : next_imu;
    if (image) {
      make_frame(static_cast<int>(seq_img), noise, frame);
    } else {
      for (std::size_t k = 0; k < small.size() / 8; ++k) {
        const double v = std::sin(seq_imu * 0.01 + k);
        std::memcpy(small.data() + 8 * k, &v, 8);
      }
    }
    const auto& data = image ? frame : small;
    t0 = thread_cpu_s();
    w0 = wall_s();
    w.write_message(image ? ch_img : ch_imu, image ? seq_img : seq_imu, t, t - 300'000, data);
    r.cpu_s += thread_cpu_s() - t0;
    r.wall_s += wall_s() - w0;
    r.raw_bytes += data.size();
    ++r.messages;
    if (image) {
      ++seq_img;
      next_img = start_ns + static_cast<std::uint64_t>(seq_img * (1e9 / 15.0));
    } else {
      ++seq_imu;
      next_imu = start_ns + static_cast<std::uint64_t>(seq_imu * (1e9 / 200.0));
    }
  }
  t0 = thread_cpu_s();
  w0 = wall_s();
  w.close();
  r.cpu_s += thread_cpu_s() - t0;
  r.wall_s += wall_s() - w0;
  r.file_bytes = std::filesystem::file_size(path);
  r.chunks = w.stats().chunk_count;
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  double seconds = 60.0;
  std::string dir = std::filesystem::temp_directory_path().string();
  bool keep = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--seconds" && i + 1 < argc) {
      seconds = std::atof(argv[++i]);
    } else if (a == "--dir" && i + 1 < argc) {
      dir = argv[++i];
    } else if (a == "--keep") {
      keep = true;
    } else {
      std::fprintf(stderr, "usage: %s [--seconds S (1..3600)] [--dir DIR] [--keep]\n", argv[0]);
      return 2;
    }
  }
  if (!(seconds >= 1.0 && seconds <= 3600.0)) {
    std::fprintf(stderr, "mcap_bench_probe: --seconds must be in [1, 3600], got %g\n", seconds);
    return 2;
  }
  std::printf("recording: %.0f s of 15 Hz %dx%d mono8 frames + 200 Hz 200-byte messages\n", seconds, kWidth, kHeight);
  for (const std::string c : {"zstd", "lz4"}) {
    const std::string path = dir + "/mcap_bench_probe_" + c + ".mcap";
    try {
      const Result r = run(c, seconds, path);
      std::printf(
          "%-4s: writer CPU %.1f ms per recorded second (%.2f %% of one core), wall %.1f ms/s; "
          "file %.1f MB of %.1f MB raw (ratio %.2f), %llu messages, %llu chunks\n",
          c.c_str(), 1e3 * r.cpu_s / seconds, 100.0 * r.cpu_s / seconds, 1e3 * r.wall_s / seconds, r.file_bytes / 1e6,
          r.raw_bytes / 1e6, static_cast<double>(r.raw_bytes) / static_cast<double>(r.file_bytes),
          static_cast<unsigned long long>(r.messages), static_cast<unsigned long long>(r.chunks));
    } catch (const std::exception& e) {
      std::fprintf(stderr, "mcap_bench_probe: %s\n", e.what());
      return 1;
    }
    if (!keep) std::filesystem::remove(path);
  }
  return 0;
}
