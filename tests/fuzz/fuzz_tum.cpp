// Harness: the TUM RGB-D dataset reader (mav_sensors: tum_text, tum_dataset). The first byte
// picks the target:
//   0 TumDataset::open on a folder made of the input (dataset_files.hpp; parts in the order of
//     kFiles), images not checked on disk; bit 7 names the folder rgbd_dataset_freiburg1_x so
//     the published intrinsics stand in for a missing camera.yaml
//   1 read_tum_image_list   2 read_tum_ground_truth   3 read_tum_accelerometer
// Each must return or throw DatasetError / ConfigError naming the file.
#include <string>
#include <vector>

#include "dataset_files.hpp"
#include "fuzz_support.hpp"
#include "mav_sensors/tum_dataset.hpp"

namespace {

const std::vector<std::string> kFiles = {"rgb.txt", "depth.txt", "camera.yaml", "groundtruth.txt", "accelerometer.txt"};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  mav::fuzz::Input in{data, size};
  const std::uint8_t selector = in.take_byte();
  try {
    switch (selector % 4) {
      case 0: {
        mav::sensors::TumReaderOptions options;
        options.check_images_exist = false;
        const std::string folder = (selector & 0x80) != 0 ? "rgbd_dataset_freiburg1_x" : "tum";
        const auto d = mav::sensors::TumDataset::open(mav::fuzz::write_folder(folder, in.rest_text(), kFiles), options);
        (void)d.associated_depth_count();
        break;
      }
      case 1:
        (void)mav::sensors::read_tum_image_list(mav::fuzz::write_scratch_file("list.txt", in.data, in.size), "/nonexistent",
                                                false, (selector & 0x80) != 0);
        break;
      case 2:
        (void)mav::sensors::read_tum_ground_truth(mav::fuzz::write_scratch_file("groundtruth.txt", in.data, in.size));
        break;
      case 3:
        (void)mav::sensors::read_tum_accelerometer(mav::fuzz::write_scratch_file("accelerometer.txt", in.data, in.size));
        break;
    }
  } catch (const mav::config::ConfigError&) {
  }
  return 0;
}
