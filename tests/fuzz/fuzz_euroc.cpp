// Harness: the EuRoC MAV dataset reader (mav_sensors: euroc_csv, euroc_calibration,
// euroc_dataset). The first byte picks the target:
//   0 EurocDataset::open on a folder made of the input (dataset_files.hpp; parts in the order of
//     kFiles), images not checked on disk
//   1 read_euroc_frames   2 read_euroc_imu   3 read_euroc_ground_truth
//   4 load_camera_calibration   5 load_imu_calibration   (1-5: the rest is that one file)
// Each must return or throw DatasetError / ConfigError (DatasetError is one) naming the file.
#include <string>
#include <vector>

#include "dataset_files.hpp"
#include "fuzz_support.hpp"
#include "mav_sensors/euroc_calibration.hpp"
#include "mav_sensors/euroc_dataset.hpp"

namespace {

const std::vector<std::string> kFiles = {
    "mav0/cam0/data.csv",    "mav0/cam0/sensor.yaml", "mav0/imu0/data.csv",
    "mav0/imu0/sensor.yaml", "mav0/state_groundtruth_estimate0/data.csv",
    "mav0/depth0/data.csv",  "mav0/depth0/sensor.yaml"};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  mav::fuzz::Input in{data, size};
  const std::uint8_t selector = in.take_byte();
  try {
    switch (selector % 6) {
      case 0: {
        mav::sensors::EurocReaderOptions options;
        options.check_images_exist = false;
        options.require_imu = (selector & 0x80) != 0;
        const auto d = mav::sensors::EurocDataset::open(mav::fuzz::write_folder("euroc", in.rest_text(), kFiles), options);
        (void)d.start_ns();
        (void)d.end_ns();
        break;
      }
      case 1:
        (void)mav::sensors::read_euroc_frames(mav::fuzz::write_scratch_file("data.csv", in.data, in.size), "/nonexistent",
                                              (selector & 0x80) != 0);
        break;
      case 2:
        (void)mav::sensors::read_euroc_imu(mav::fuzz::write_scratch_file("data.csv", in.data, in.size));
        break;
      case 3:
        (void)mav::sensors::read_euroc_ground_truth(mav::fuzz::write_scratch_file("data.csv", in.data, in.size));
        break;
      case 4:
        (void)mav::sensors::load_camera_calibration(mav::fuzz::write_scratch_file("sensor.yaml", in.data, in.size));
        break;
      case 5:
        (void)mav::sensors::load_imu_calibration(mav::fuzz::write_scratch_file("sensor.yaml", in.data, in.size));
        break;
    }
  } catch (const mav::config::ConfigError&) {
  }
  return 0;
}
