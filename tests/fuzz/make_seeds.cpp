// Writes the binary seed corpora of the fuzz harnesses into tests/fuzz/corpus/ (the text seeds
// are copies of committed configs, see tests/fuzz/README.md). Deterministic: the same files on
// every run, so the committed seeds change only when this generator or a type does.
//
//   fuzz_make_seeds [CORPUS_DIR]      (default: <source>/tests/fuzz/corpus)
//
// fuzz_cdr: one valid sample of every IDL type (RandomCdrWriter, selector byte = type index);
// fuzz_validators: one accepted message per validator, serialized by the generated types;
// fuzz_mcap: small recordings of each chunk compression; fuzz_planner_library: a small library.
#include <fastdds/rtps/common/SerializedPayload.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "fuzz_support.hpp"
#include "idl_type_list.hpp"
#include "mav_introspection/idl_schema.hpp"
#include "mav_mcap/writer.hpp"
#include "mav_planner/library.hpp"
#include "mav_planner/library_io.hpp"
#include "random_cdr.hpp"

namespace {

namespace fs = std::filesystem;
using Bytes = std::vector<std::uint8_t>;
using eprosima::fastrtps::rtps::SerializedPayload_t;

void write(const fs::path& path, const Bytes& bytes) {
  fs::create_directories(path.parent_path());
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  if (!out) throw std::runtime_error("cannot write " + path.string());
}

Bytes with_selector(std::uint8_t selector, const Bytes& body) {
  Bytes out{selector};
  out.insert(out.end(), body.begin(), body.end());
  return out;
}

template <class PubSubT>
Bytes cdr(typename PubSubT::type sample) {
  PubSubT type;
  SerializedPayload_t payload(type.getSerializedSizeProvider(&sample)());
  if (!type.serialize(&sample, &payload)) throw std::runtime_error("serialize failed");
  return Bytes(payload.data, payload.data + payload.length);
}

template <class T>
void append(Bytes& b, T v) {
  std::uint8_t raw[sizeof(T)];
  std::memcpy(raw, &v, sizeof(T));
  b.insert(b.end(), raw, raw + sizeof(T));
}

void cdr_seeds(const fs::path& dir) {
  const auto schemas = mav::introspection::SchemaSet::from_embedded();
  std::vector<std::string> names;
#define MAV_NAME(T) names.push_back(#T);
  MAV_FUZZ_IDL_TYPES(MAV_NAME)
#undef MAV_NAME
  for (std::size_t i = 0; i < names.size(); ++i) {
    mav::test::RandomCdrWriter random(static_cast<std::uint32_t>(1000 + i));
    const std::string stem = names[i].substr(names[i].rfind(':') + 1);
    write(dir / ("type" + std::to_string(100 + i).substr(1) + "_" + stem), with_selector(static_cast<std::uint8_t>(i),
                                                                                       random.sample(schemas.get_struct(names[i]))));
  }
}

void validator_seeds(const fs::path& dir) {
  sensor_msgs::msg::Image image;
  image.header().stamp().sec(12);
  image.header().frame_id("cam_front");
  image.width(4);
  image.height(3);
  image.encoding("mono8");
  image.step(4);
  image.data(std::vector<std::uint8_t>(12, 128));
  write(dir / "0_image_mono8", with_selector(0, cdr<sensor_msgs::msg::ImagePubSubType>(image)));
  image.encoding("32FC1");
  image.step(16);
  image.data(std::vector<std::uint8_t>(48, 0));
  write(dir / "0_image_32fc1", with_selector(0, cdr<sensor_msgs::msg::ImagePubSubType>(image)));

  sensor_msgs::msg::CompressedImage jpeg;
  jpeg.format("jpeg");
  std::vector<std::uint8_t> encoded;
  cv::imencode(".jpg", cv::Mat(8, 8, CV_8UC1, cv::Scalar(90)), encoded, {cv::IMWRITE_JPEG_QUALITY, 50});
  jpeg.data(encoded);
  write(dir / "1_compressed_jpeg", with_selector(1, cdr<sensor_msgs::msg::CompressedImagePubSubType>(jpeg)));
  jpeg.format("png");
  cv::imencode(".png", cv::Mat(4, 4, CV_8UC1, cv::Scalar(7)), encoded);
  jpeg.data(encoded);
  write(dir / "1_compressed_png", with_selector(1, cdr<sensor_msgs::msg::CompressedImagePubSubType>(jpeg)));

  sensor_msgs::msg::Imu imu;
  imu.angular_velocity().x(0.1);
  imu.linear_acceleration().z(9.81);
  write(dir / "2_imu", with_selector(2, cdr<sensor_msgs::msg::ImuPubSubType>(imu)));

  sensor_msgs::msg::CameraInfo info;
  info.width(640);
  info.height(480);
  info.distortion_model("plumb_bob");
  info.d({-0.1, 0.01, 0.0, 0.0, 0.0});
  info.k({500.0, 0.0, 320.0, 0.0, 500.0, 240.0, 0.0, 0.0, 1.0});
  write(dir / "3_camera_info", with_selector(3, cdr<sensor_msgs::msg::CameraInfoPubSubType>(info)));

  sensor_msgs::msg::Range range;
  range.min_range(0.1f);
  range.max_range(20.0f);
  range.range(1.5f);
  write(dir / "4_range", with_selector(4, cdr<sensor_msgs::msg::RangePubSubType>(range)));

  Bytes stamps{5};
  append<std::int64_t>(stamps, 60'000'000'000LL);
  for (std::int64_t t : {1'000'000'000LL, 1'005'000'000LL, 1'005'000'000LL, 900'000'000LL}) {
    stamps.push_back(0);
    append(stamps, t);
  }
  stamps.push_back(1);
  append<std::int32_t>(stamps, 2);
  append<std::uint32_t>(stamps, 5);
  write(dir / "5_stamps", stamps);

  mav::msg::Trajectory trajectory;
  trajectory.vehicle_id("mav1");
  trajectory.header().t_ns(2'000'000'000);
  trajectory.start_t_ns(2'000'000'000);
  for (int i = 0; i < 3; ++i) {
    mav::msg::TrajectoryPoint p;
    p.t_from_start_s(0.5 * i);
    p.pos_w_m({0.5 * i, 0.0, 1.5});
    p.vel_w_mps({1.0, 0.0, 0.0});
    trajectory.points().push_back(p);
  }
  Bytes t{6 | 0x80};
  for (double v : {0.0, 0.0, 1.5}) append(t, v);
  append<std::int64_t>(t, 1'000'000'000);
  const Bytes traj = cdr<mav::msg::TrajectoryPubSubType>(trajectory);
  t.insert(t.end(), traj.begin(), traj.end());
  write(dir / "6_trajectory", t);

  mav::msg::AttitudeCommand command;
  command.vehicle_id("mav1");
  command.roll_rad(0.05);
  command.pitch_rad(0.1);
  command.yaw_mode(mav::msg::YAW_RATE);
  command.yaw_rate_radps(0.2);
  command.vertical_mode(mav::msg::VERTICAL_CLIMB_RATE);
  command.climb_rate_mps(0.3);
  Bytes c{7};
  append(c, 1.25);
  const Bytes cmd = cdr<mav::msg::AttitudeCommandPubSubType>(command);
  c.insert(c.end(), cmd.begin(), cmd.end());
  write(dir / "7_attitude_command", c);
}

void mcap_seeds(const fs::path& dir) {
  for (const char* compression : {"none", "zstd", "lz4"}) {
    mav::mcap::WriterOptions options;
    options.compression = compression;
    options.chunk_size_bytes = 96;  // several chunks in a few hundred bytes
    const std::string path = mav::fuzz::write_scratch_file("seed.mcap", "");
    {
      mav::mcap::Writer writer(options);
      writer.open(path);
      const std::uint16_t schema = writer.add_schema("mav::core::Header", "ros2idl", std::string_view("module mav { };"));
      const std::uint16_t a = writer.add_channel(schema, "rt/mav1/a", "cdr", {{"offered_qos_profiles", ""}});
      const std::uint16_t b = writer.add_channel(0, "rt/mav1/b");
      for (std::uint32_t i = 0; i < 6; ++i) {
        const Bytes payload(8 + 4 * i, static_cast<std::uint8_t>(i));
        // b's log times go backwards against a's, so log-time order differs from file order.
        writer.write_message(i % 2 ? a : b, i, i % 2 ? 1000 + i : 2000 - i, 500 + i, payload);
      }
      writer.close();
    }
    std::ifstream in(path, std::ios::binary);
    const Bytes file((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    write(dir / (std::string("recording_") + compression + ".mcap"), with_selector(1, file));
  }
}

void library_seed(const fs::path& dir) {
  mav::planner::LibraryOptions small;
  small.segments = 2;
  small.choices = 3;
  small.length_m = 1.0;
  small.spacing_m = 0.25;
  small.budget = 4;
  const std::string text = mav::planner::library_to_text(mav::planner::build_library(small));
  write(dir / "small_library.txt", with_selector(0, Bytes(text.begin(), text.end())));
}

}  // namespace

int main(int argc, char** argv) {
  const fs::path corpus = argc > 1 ? fs::path(argv[1]) : mav::fuzz::source_dir() / "tests/fuzz/corpus";
  try {
    cdr_seeds(corpus / "fuzz_cdr");
    validator_seeds(corpus / "fuzz_validators");
    mcap_seeds(corpus / "fuzz_mcap");
    library_seed(corpus / "fuzz_planner_library");
  } catch (const std::exception& e) {
    std::cerr << "fuzz_make_seeds: " << e.what() << std::endl;
    return 1;
  }
  std::cout << "fuzz_make_seeds: wrote the binary seeds under " << corpus.string() << std::endl;
  return 0;
}
