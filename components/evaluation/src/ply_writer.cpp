#include "mav_evaluation/ply_writer.hpp"

#include <sstream>
#include <stdexcept>

#include "mav_files/atomic_file.hpp"

namespace mav::evaluation {

std::size_t write_ply(const std::string& path, const std::vector<ColoredPoint>& points) {
  std::size_t finite = 0;
  for (const ColoredPoint& p : points) finite += p.p_m.allFinite() ? 1 : 0;
  std::ostringstream out;
  out << "ply\nformat ascii 1.0\ncomment mav eval: semi-dense keyframe points, metres\n"
      << "element vertex " << finite << "\nproperty float x\nproperty float y\nproperty float z\n"
      << "property uchar red\nproperty uchar green\nproperty uchar blue\nend_header\n";
  for (const ColoredPoint& p : points) {
    if (!p.p_m.allFinite()) continue;
    const int g = p.gray;
    out << p.p_m.x() << ' ' << p.p_m.y() << ' ' << p.p_m.z() << ' ' << g << ' ' << g << ' ' << g << '\n';
  }
  try {
    files::write_file_atomically(path, out.str());
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(std::string("cannot write PLY ") + e.what());
  }
  return finite;
}

}  // namespace mav::evaluation
