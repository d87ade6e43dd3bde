#pragma once
// File output for the dataset writers, every failure a DatasetError naming the file.
// Internal to mav_sensors.
#include <Eigen/Geometry>
#include <cstddef>
#include <filesystem>
#include <fstream>
#include <opencv2/core.hpp>
#include <string>

#include "mav_files/atomic_file.hpp"

namespace mav::sensors::detail {

/// Creates `dir` and its parents.
void create_folder(const std::filesystem::path& dir);
/// A file written row by row while an export runs, under a temporary name beside `path` until
/// close_output renames it there: an export stopped half-way (an error, Ctrl-C) never leaves a
/// data.csv that names half the frames as if it were complete.
class OutputFile {
 public:
  OutputFile() = default;
  /// Opens the temporary; throws DatasetError naming `path` when it cannot.
  explicit OutputFile(const std::filesystem::path& path);
  template <class T>
  OutputFile& operator<<(const T& value) {
    out_ << value;
    return *this;
  }

 private:
  friend void close_output(OutputFile& out, const std::filesystem::path& path);
  mav::files::AtomicFileWriter file_;
  std::ofstream out_;
};

/// Opens `path` for writing (see OutputFile); throws when it cannot.
OutputFile open_output(const std::filesystem::path& path);
/// Closes `out`, throws when anything written to it was lost, and renames it onto `path`.
void close_output(OutputFile& out, const std::filesystem::path& path);
/// Writes `content` to `path` in one go (temporary beside it, then a rename).
void write_text_file(const std::filesystem::path& path, const std::string& content);
/// Writes `image` as a PNG with zlib level `compression` (temporary beside it, then a rename).
void write_png_file(const std::filesystem::path& path, const cv::Mat& image, int compression);

/// EuRoC's `key: {cols: 4, rows: 4, data: [16 numbers, row-major]}` YAML block.
std::string transform_yaml_block(const std::string& key, const Eigen::Isometry3d& T);

}  // namespace mav::sensors::detail
