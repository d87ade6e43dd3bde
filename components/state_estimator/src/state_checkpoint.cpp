#include "mav_state_estimator/state_checkpoint.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "mav_files/atomic_file.hpp"

namespace mav::state_estimator {

namespace {
constexpr const char* kMagic = "mav_state_checkpoint";
constexpr int kVersion = 1;
}  // namespace

void write_checkpoint(const std::string& path, const StateCheckpoint& c) {
  char line[512];
  const Eigen::Quaterniond q = c.q_world_body.normalized();
  std::snprintf(line, sizeof line, "%s %d %lld %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g\n", kMagic,
                kVersion, static_cast<long long>(c.t_ns), c.pos_w_m.x(), c.pos_w_m.y(), c.pos_w_m.z(), c.vel_w_mps.x(),
                c.vel_w_mps.y(), c.vel_w_mps.z(), q.x(), q.y(), q.z(), q.w());
  try {
    // A restarted estimator reads it at once: never half a line (temporary beside it + rename).
    files::write_file_atomically(path, line);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(std::string("state checkpoint ") + e.what());
  }
}

std::optional<StateCheckpoint> read_checkpoint(const std::string& path) {
  std::ifstream in(path);
  if (!in) return std::nullopt;
  std::string line;
  std::getline(in, line);
  std::istringstream fields(line);
  std::string magic;
  int version = 0;
  long long t = 0;
  double v[10];
  fields >> magic >> version >> t;
  for (double& x : v) fields >> x;
  const auto bad = [&](const std::string& why) {
    return std::runtime_error("state checkpoint " + path + ": " + why + " (line: '" + line.substr(0, 120) + "')");
  };
  if (magic != kMagic) throw bad("not a state checkpoint");
  if (version != kVersion) throw bad("version " + std::to_string(version) + ", expected " + std::to_string(kVersion));
  if (fields.fail()) throw bad("expected t_ns and 10 numbers");
  for (const double x : v) {
    if (!std::isfinite(x)) throw bad("a value is not finite");
  }
  StateCheckpoint c;
  c.t_ns = t;
  c.pos_w_m = {v[0], v[1], v[2]};
  c.vel_w_mps = {v[3], v[4], v[5]};
  c.q_world_body = Eigen::Quaterniond(v[9], v[6], v[7], v[8]);
  if (std::abs(c.q_world_body.norm() - 1.0) > 1e-3) throw bad("the attitude quaternion is not of unit length");
  return c;
}

}  // namespace mav::state_estimator
