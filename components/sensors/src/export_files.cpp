#include "export_files.hpp"

#include <cmath>
#include <cstdint>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <vector>

#include "euroc_csv.hpp"
#include "mav_sensors/dataset_error.hpp"

namespace mav::sensors::detail {

namespace fs = std::filesystem;

void create_folder(const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw DatasetError(dir.string(), 0, "a folder that can be created", ec.message());
}

OutputFile::OutputFile(const fs::path& path) : file_(path), out_(file_.tmp_path(), std::ios::binary | std::ios::trunc) {
  if (!out_) throw DatasetError(path.string(), 0, "a writable file", "cannot create it");
}

OutputFile open_output(const fs::path& path) { return OutputFile(path); }

void close_output(OutputFile& out, const fs::path& path) {
  out.out_.close();
  if (!out.out_) throw DatasetError(path.string(), 0, "a writable file", "a write error (disk full?)");
  try {
    out.file_.commit();
  } catch (const std::exception& e) {
    throw DatasetError(path.string(), 0, "a writable file", e.what());
  }
}

void write_text_file(const fs::path& path, const std::string& content) {
  try {
    files::write_file_atomically(path, content);
  } catch (const std::runtime_error& e) {
    throw DatasetError(path.string(), 0, "a writable file", e.what());
  }
}

void write_png_file(const fs::path& path, const cv::Mat& image, int compression) {
  const std::vector<int> params = {cv::IMWRITE_PNG_COMPRESSION, compression};
  files::AtomicFileWriter file(path);
  bool written = false;
  try {
    written = cv::imwrite(file.tmp_path().string(), image, params);
  } catch (const cv::Exception& e) {
    throw DatasetError(path.string(), 0, "a writable PNG file", e.what());
  }
  if (!written) throw DatasetError(path.string(), 0, "a writable PNG file", "cannot write it");
  try {
    file.commit();
  } catch (const std::runtime_error& e) {
    throw DatasetError(path.string(), 0, "a writable PNG file", e.what());
  }
}

std::string transform_yaml_block(const std::string& key, const Eigen::Isometry3d& T) {
  const Eigen::Matrix4d m = T.matrix();
  std::ostringstream s;
  s << key << ":\n  cols: 4\n  rows: 4\n  data: [";
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) {
      const double v = m(r, c) == 0.0 ? 0.0 : m(r, c);  // no "-0"
      s << format_exact(v) << (r == 3 && c == 3 ? "]\n" : c == 3 ? "," : ", ");
    }
    if (r < 3) s << "\n         ";
  }
  return s.str();
}

}  // namespace mav::sensors::detail
