// Replays a recording of the VO's inputs (gyro, metric positions, frames in the order the node
// handed them over) through DirectVo and prints one line per frame; with a ground-truth file
// (JSON lines of sim/ground_truth: t_ns, pos_w_m, quat_w_b) also the pose errors.
//   direct_vo_replay_probe <dir with events.txt and <t_ns>.pgm> [config.yaml] [truth.jsonl]
// Not a test: a debugging tool for closed-loop tracking losses.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "mav_config/config.hpp"
#include "mav_direct_vo/direct_vo.hpp"
#include "mav_geometry/so3.hpp"

namespace {

struct Truth {
  Eigen::Vector3d p;
  Eigen::Quaterniond q;
};

/// Minimal parser for the three fields of a GroundTruth JSON line.
bool parse_truth(const std::string& line, std::int64_t& t, Truth& tr) {
  const auto num_after = [&](const std::string& key, std::size_t& pos) -> bool {
    pos = line.find(key);
    if (pos == std::string::npos) return false;
    pos += key.size();
    return true;
  };
  std::size_t pos;
  if (!num_after("\"t_ns\":", pos)) return false;
  t = std::atoll(line.c_str() + pos);
  if (!num_after("\"pos_w_m\":[", pos)) return false;
  double v[4];
  if (std::sscanf(line.c_str() + pos, "%lf,%lf,%lf", &v[0], &v[1], &v[2]) != 3) return false;
  tr.p = Eigen::Vector3d(v[0], v[1], v[2]);
  if (!num_after("\"quat_w_b\":[", pos)) return false;
  if (std::sscanf(line.c_str() + pos, "%lf,%lf,%lf,%lf", &v[0], &v[1], &v[2], &v[3]) != 4) return false;
  tr.q = Eigen::Quaterniond(v[3], v[0], v[1], v[2]);
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace mav::direct_vo;
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s <record dir> [config.yaml] [truth.jsonl]\n", argv[0]);
    return 2;
  }
  const std::string dir = argv[1];
  DirectVoOptions o;
  if (argc > 2 && std::string(argv[2]) != "-") {
    const mav::config::Node n = mav::config::Node::load_file(argv[2]);
    if (n.has("vo")) o = DirectVoOptions::from_config(n.child("vo"));
  }
  o.camera = {400.0, 400.0, 319.5, 239.5, 640, 480};
  if (const char* f = std::getenv("MAV_VO_FOLD")) o.fold_scale_into_map = std::atoi(f) != 0;
  if (const char* c = std::getenv("MAV_VO_PRIOR_SIGMA")) o.imu_rotation_prior_sigma_rad = std::atof(c);
  std::map<std::int64_t, Truth> truth;
  if (argc > 3) {
    std::ifstream tf(argv[3]);
    std::string line;
    while (std::getline(tf, line)) {
      std::int64_t t;
      Truth tr;
      if (parse_truth(line, t, tr)) truth[t] = tr;
    }
  }
  bool have_R0 = false;
  DirectVo* vo = nullptr;
  std::unique_ptr<DirectVo> vo_holder;
  std::ifstream ev(dir + "/events.txt");
  std::string line;
  const double t_from = std::getenv("MAV_REPLAY_FROM") ? std::atof(std::getenv("MAV_REPLAY_FROM")) : 0.0;
  const double t_to = std::getenv("MAV_REPLAY_TO") ? std::atof(std::getenv("MAV_REPLAY_TO")) : 1e9;
  const bool quiet = std::getenv("MAV_REPLAY_QUIET") != nullptr;
  std::vector<std::pair<char, std::string>> pending;
  bool have_prev = false;
  Eigen::Isometry3d prev_est, prev_true;
  double prev_ts = 0.0;
  std::size_t frames = 0, lost = 0, tracked = 0, init = 0;
  const Eigen::Isometry3d T_body_cam = o.T_body_cam;
  while (std::getline(ev, line)) {
    std::istringstream is(line);
    char kind;
    long long t;
    is >> kind >> t;
    const double ts = 1e-9 * static_cast<double>(t);
    if (kind == 'G' || kind == 'P') {
      double x, y, z;
      is >> x >> y >> z;
      if (ts < t_from - 3.0) continue;
      if (!vo) {
        pending.emplace_back(kind, line);
        continue;
      }
      if (kind == 'G') vo->add_gyro(t, {x, y, z});
      else vo->add_metric_position(t, {x, y, z});
      continue;
    }
    if (ts < t_from || ts > t_to) continue;
    if (!vo) {
      // Initial attitude from the truth when there is one (the node starts level).
      if (!truth.empty()) {
        auto it = truth.lower_bound(t);
        if (it != truth.end()) {
          o.initial_R_world_body = it->second.q.toRotationMatrix();
          have_R0 = true;
        }
      }
      vo_holder = std::make_unique<DirectVo>(o);
      vo = vo_holder.get();
      for (const auto& [k, l] : pending) {
        std::istringstream ps(l);
        char kk;
        long long tt;
        double x, y, z;
        ps >> kk >> tt >> x >> y >> z;
        if (k == 'G') vo->add_gyro(tt, {x, y, z});
        else vo->add_metric_position(tt, {x, y, z});
      }
      pending.clear();
    }
    const cv::Mat img = cv::imread(dir + "/" + std::to_string(t) + ".pgm", cv::IMREAD_GRAYSCALE);
    const VoFrameResult r = vo->process_frame(t, img);
    ++frames;
    if (r.status == VoStatus::kLost) ++lost;
    if (r.status == VoStatus::kTracking) ++tracked;
    if (r.status == VoStatus::kInitialising) ++init;
    double pos_err = -1.0, rot_err = -1.0;
    Eigen::Vector3d rot_err_cam = Eigen::Vector3d::Zero();
    double step_rot_err = -1.0, true_rate = -1.0, height = -1.0, step_trans_err = -1.0;
    if (!truth.empty()) {
      auto it = truth.lower_bound(t);
      if (it != truth.end() && std::llabs(it->first - t) < 20'000'000) {
        Eigen::Isometry3d T_wb = Eigen::Isometry3d::Identity();
        T_wb.linear() = it->second.q.toRotationMatrix();
        T_wb.translation() = it->second.p;
        const Eigen::Isometry3d T_wc = T_wb * T_body_cam;
        pos_err = (r.T_world_cam.translation() - T_wc.translation()).norm();
        rot_err = mav::geometry::rotation_angle_rad(r.T_world_cam.linear().transpose() * T_wc.linear()) * 57.29578;
        rot_err_cam = mav::geometry::so3_log(T_wc.linear().transpose() * r.T_world_cam.linear()) * 57.29578;
        height = T_wb.translation().z();
        if (have_prev) {
          const Eigen::Matrix3d dR_est = prev_est.linear().transpose() * r.T_world_cam.linear();
          const Eigen::Matrix3d dR_true = prev_true.linear().transpose() * T_wc.linear();
          step_rot_err = mav::geometry::rotation_angle_rad(dR_est.transpose() * dR_true) * 57.29578;
          true_rate = mav::geometry::rotation_angle_rad(dR_true) * 57.29578 / (ts - prev_ts);
          const Eigen::Vector3d dt_est = prev_est.linear().transpose() * (r.T_world_cam.translation() - prev_est.translation());
          const Eigen::Vector3d dt_true = prev_true.linear().transpose() * (T_wc.translation() - prev_true.translation());
          step_trans_err = std::acos(std::clamp(dt_est.normalized().dot(dt_true.normalized()), -1.0, 1.0)) * 57.29578;
        }
        have_prev = true;
        prev_est = r.T_world_cam;
        prev_true = T_wc;
        prev_ts = ts;
      }
    }
    if (!quiet) {
      std::printf("%8.3f %-12s kf %4llu%s usable %.3f good %.3f rms %6.2f it %3d pts %5d gain %.3f bias %6.2f cov %.3f scale %.3f pos_err %.2f rot_err %.2f [%.1f %.1f %.1f] step_rot_err %.3f step_dir_err %.1f rate %.1f h %.2f%s\n",
                  ts, vo_status_name(r.status), (unsigned long long)r.keyframe_id, r.is_new_keyframe ? "*" : " ",
                  r.usable_fraction, r.tracking.good_fraction, r.residual_rms, r.tracking.iterations, r.tracking.points,
                  r.tracking.brightness_gain, r.tracking.brightness_bias, r.depth_coverage, r.scale, pos_err, rot_err,
                  rot_err_cam.x(), rot_err_cam.y(), rot_err_cam.z(), step_rot_err, step_trans_err, true_rate, height,
                  r.imu_prior_used ? "" : " noprior");
    }
  }
  (void)have_R0;
  const auto& c = vo ? vo->counters() : VoCounters{};
  std::printf("frames %zu tracked %zu lost %zu init %zu losses %llu reinit %llu keyframes %llu gyro_gaps %llu\n", frames,
              tracked, lost, init, (unsigned long long)c.tracking_losses, (unsigned long long)c.reinitialisations,
              (unsigned long long)c.keyframes, (unsigned long long)c.gyro_gaps);
  return 0;
}
