#include "mav_direct_vo/sim/vo_flight.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cmath>
#include <random>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "mav_geometry/se3.hpp"
#include "mav_geometry/so3.hpp"
#include "mav_sensors/sim_imu.hpp"
#include "mav_world/camera_renderer.hpp"
#include "mav_world/forest.hpp"
#include "mav_world/top_down.hpp"

namespace mav::direct_vo::sim {

namespace {

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  const std::size_t k = std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

Eigen::Isometry3d T_world_body(const sensors::PathState& s) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = s.q_world_body.toRotationMatrix();
  T.translation() = s.p_world_m;
  return T;
}

double rmse(const std::vector<double>& sq) {
  if (sq.empty()) return 0.0;
  double s = 0.0;
  for (double v : sq) s += v;
  return std::sqrt(s / static_cast<double>(sq.size()));
}

/// Depth errors binned by true depth, as in the seed's Fig. 7.
struct DepthErrors {
  std::vector<double> sq15, rel15, sq510, rel510, rel10;
  void add(double ze, double zt) {
    const double err = ze - zt, rel = std::abs(err) / zt;
    if (zt >= 1.0 && zt < 5.0) {
      sq15.push_back(err * err);
      rel15.push_back(rel);
    } else if (zt >= 5.0 && zt < 10.0) {
      sq510.push_back(err * err);
      rel510.push_back(rel);
    }
    if (zt < 10.0) rel10.push_back(rel);
  }
  static DepthBin bin(const std::vector<double>& sq, const std::vector<double>& rel) {
    DepthBin b{rmse(sq), percentile(rel, 0.5), sq.size()};
    std::vector<double> kept;
    for (std::size_t k = 0; k < sq.size(); ++k) {
      if (rel[k] <= 0.25) kept.push_back(sq[k]);
    }
    b.gross_fraction = sq.empty() ? 0.0 : 1.0 - static_cast<double>(kept.size()) / static_cast<double>(sq.size());
    b.rmse_without_gross_m = rmse(kept);
    return b;
  }
  void finish(DepthBin& b15, DepthBin& b510, double& median10) const {
    b15 = bin(sq15, rel15);
    b510 = bin(sq510, rel510);
    median10 = percentile(rel10, 0.5);
  }
};

PinholeIntrinsics intrinsics(const world::PinholeCamera& c) {
  return {c.fx_px, c.fy_px, c.cx_px, c.cy_px, c.width_px, c.height_px};
}

}  // namespace

VoFlightReport run_vo_flight(const VoFlightOptions& o) {
  VoFlightReport rep;
  o.path.validate();
  const world::Forest forest = world::generate_forest(o.forest);
  world::RenderOptions ro;
  ro.noise_sigma = o.image_noise_sigma;
  world::CameraRenderer renderer(forest, o.camera, ro);
  DirectVoOptions vo_opt = o.vo;
  vo_opt.camera = intrinsics(o.camera);
  vo_opt.T_body_cam = DirectVoOptions::default_T_body_cam();
  const sensors::PathState s0 = sensors::path_state_at(o.path, 0.0);
  vo_opt.initial_R_world_body = s0.q_world_body.toRotationMatrix();
  DirectVo vo(vo_opt);

  sensors::SimImuOptions imu_opt;
  imu_opt.seed = o.imu_seed;
  imu_opt.rate_hz = o.imu_rate_hz;
  sensors::SimImu imu(imu_opt);
  std::mt19937_64 rng(o.imu_seed + 99);
  std::normal_distribution<double> noise(0.0, 1.0);

  const auto ns = [](double t) { return static_cast<std::int64_t>(std::llround(t * 1e9)); };
  const int n_frames = static_cast<int>(std::floor(o.path.duration_s * o.frame_rate_hz)) + 1;
  const double imu_dt = 1.0 / o.imu_rate_hz;
  double t_imu = 0.0;
  std::vector<double> ms, depth_ratios;
  DepthErrors all, conf;
  double cov_sum = 0.0, cov_conf_sum = 0.0;
  std::size_t cov_n = 0;
  cv::Mat kf_true_depth, last_est, last_var;
  Eigen::Isometry3d T_wkf_true = Eigen::Isometry3d::Identity();
  std::vector<Eigen::Vector3d> true_pos, est_pos;
  world::RenderedFrame frame;
  for (int i = 0; i < n_frames; ++i) {
    const double t = i / o.frame_rate_hz;
    // Side inputs up to the frame time: gyro at its rate, metric position at the frame rate.
    while (t_imu <= t + 1e-12) {
      const sensors::PathState s = sensors::path_state_at(o.path, t_imu);
      const sensors::ImuSample smp = imu.sample(ns(t_imu), {s.q_world_body, s.omega_body_radps, s.a_world_mps2});
      vo.add_gyro(smp.t_ns, smp.gyro_radps);
      t_imu += imu_dt;
    }
    const sensors::PathState s = sensors::path_state_at(o.path, t);
    Eigen::Vector3d p_meas = s.p_world_m;
    if (o.metric_position_scale != 1.0 && t >= o.metric_position_scale_after_s) {
      const Eigen::Vector3d p0 = sensors::path_state_at(o.path, o.metric_position_scale_after_s).p_world_m;
      p_meas = p0 + o.metric_position_scale * (s.p_world_m - p0);
    }
    if (o.metric_position_noise_m > 0.0) p_meas += o.metric_position_noise_m * Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
    if (t >= o.metric_position_from_s - 1e-12) vo.add_metric_position(ns(t), p_meas);
    const Eigen::Isometry3d T_wc_true = T_world_body(s) * vo_opt.T_body_cam;
    world::FrameParams fp;
    fp.noise_seed = static_cast<std::uint64_t>(i);
    renderer.render(T_wc_true, frame, fp);

    if (o.jpeg_quality > 0) {
      std::vector<std::uint8_t> jpeg;
      cv::imencode(".jpg", frame.image_u8, jpeg, {cv::IMWRITE_JPEG_QUALITY, o.jpeg_quality});
      cv::imdecode(jpeg, cv::IMREAD_GRAYSCALE).copyTo(frame.image_u8);
    }
    const auto t0 = std::chrono::steady_clock::now();
    const VoFrameResult r = vo.process_frame(ns(t), frame.image_u8);
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    ++rep.frames;
    if (o.trace_keyframes) {
      std::fprintf(stderr, "ms frame %d total %.2f track %.2f map %.2f reg %.2f kf %d status %s\n", i, ms.back(), r.tracking_ms,
                   r.mapping_ms, r.regularize_ms, r.is_new_keyframe ? 1 : 0, vo_status_name(r.status));
    }
    if (r.status == VoStatus::kTracking) ++rep.tracked;
    if (r.status == VoStatus::kLost) ++rep.lost;
    if (r.status == VoStatus::kInitialising) ++rep.initialising;
    if (o.trace_keyframes && r.is_new_keyframe && !kf_true_depth.empty() && !last_est.empty()) {
      double sq15 = 0.0, sq510 = 0.0;
      std::vector<std::pair<double, std::string>> worst;
      for (int y = 0; y < last_est.rows; ++y) {
        for (int x = 0; x < last_est.cols; ++x) {
          const float ze = last_est.at<float>(y, x), zt = kf_true_depth.at<float>(y, x);
          if (!std::isfinite(ze) || !std::isfinite(zt) || zt < 1.0f || zt > 10.0f) continue;
          const double e2 = (ze - zt) * (ze - zt);
          (zt <= 5.0f ? sq15 : sq510) += e2;
          if (std::abs(ze - zt) > 0.25 * zt) {
            char buf[160];
            std::snprintf(buf, sizeof buf, "px %d %d true %.2f est %.2f rel_sigma %.3f", x, y, zt, ze,
                          std::sqrt(last_var.at<float>(y, x)) * ze);
            worst.emplace_back(e2, buf);
          }
        }
      }
      std::sort(worst.begin(), worst.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
      std::fprintf(stderr, "keyframe before frame %d: sq [1,5] %.0f [5,10] %.0f m^2, %zu gross\n", i, sq15, sq510, worst.size());
      for (std::size_t k = 0; k < std::min<std::size_t>(worst.size(), 6); ++k) std::fprintf(stderr, "   %s\n", worst[k].second.c_str());
    }
    if (r.is_new_keyframe) {
      frame.depth_m.copyTo(kf_true_depth);
      T_wkf_true = T_wc_true;
    }
    if (o.on_depth && vo.has_keyframe()) {
      VoDepthSample sample;
      sample.frame_t_ns = ns(t);
      sample.keyframe_id = vo.keyframe_id();
      sample.is_new_keyframe = r.is_new_keyframe;
      sample.inv_depth_per_m = vo.keyframe_inv_depth_per_m();
      sample.inv_depth_var = vo.keyframe_inv_depth_var();
      sample.camera = vo.camera();
      sample.T_world_keyframe_est = vo.T_world_keyframe();
      sample.T_world_keyframe_true = T_wkf_true;
      sample.keyframe_true_depth_m = kf_true_depth.clone();
      o.on_depth(sample);
    }
    if (o.trace_keyframes) {
      last_est = vo.keyframe_depth_m();
      last_var = vo.keyframe_inv_depth_var();
    }
    true_pos.push_back(T_wc_true.translation());
    est_pos.push_back(r.T_world_cam.translation());
    const double e = (r.T_world_cam.translation() - T_wc_true.translation()).norm();
    rep.max_position_error_m = std::max(rep.max_position_error_m, e);
    rep.final_position_error_m = e;
    rep.final_rotation_error_deg =
        geometry::rotation_angle_rad(r.T_world_cam.linear().transpose() * T_wc_true.linear()) * 180.0 / 3.14159265358979;
    rep.final_scale = r.scale;
    if (o.trace) {
      const Eigen::Vector3d ev = geometry::so3_log(r.T_world_cam.linear().transpose() * T_wc_true.linear()) * 57.2957795;
      const Eigen::Vector3d ep = T_wc_true.linear().transpose() * (r.T_world_cam.translation() - T_wc_true.translation());
      std::fprintf(stderr, "    rot_err_cam [%.3f %.3f %.3f] deg pos_err_cam [%.3f %.3f %.3f] m\n", ev.x(), ev.y(), ev.z(), ep.x(),
                   ep.y(), ep.z());
      std::fprintf(stderr, "%3d t %.3f %-12s kf %llu%s pos_err %.3f rot_err %.3f deg usable %.2f good %.2f rms %.1f it %d cov %.3f scale %.3f\n",
                   i, t, vo_status_name(r.status), (unsigned long long)r.keyframe_id, r.is_new_keyframe ? "*" : " ", e,
                   rep.final_rotation_error_deg, r.usable_fraction, r.tracking.good_fraction, r.residual_rms,
                   r.tracking.iterations, r.depth_coverage, r.scale);
    }
    if (i > 0) rep.distance_m += (true_pos[static_cast<std::size_t>(i)] - true_pos[static_cast<std::size_t>(i - 1)]).norm();

    if (t < o.eval_after_s || r.status == VoStatus::kLost || kf_true_depth.empty()) continue;
    const cv::Mat est = vo.keyframe_depth_m();
    const cv::Mat inv = vo.keyframe_inv_depth_per_m();
    const cv::Mat var = vo.keyframe_inv_depth_var();
    std::vector<double> ratios;
    std::size_t valid = 0, valid_conf = 0;
    for (int y = 0; y < est.rows; ++y) {
      const float* pe = est.ptr<float>(y);
      const float* pt = kf_true_depth.ptr<float>(y);
      const float* pi = inv.ptr<float>(y);
      const float* pv = var.ptr<float>(y);
      for (int x = 0; x < est.cols; ++x) {
        if (!std::isfinite(pe[x])) continue;
        ++valid;
        const bool confident = std::sqrt(pv[x]) <= o.confident_max_rel_sigma * pi[x];
        valid_conf += confident;
        if (!std::isfinite(pt[x])) continue;
        const double zt = pt[x], ze = pe[x];
        ratios.push_back(ze / zt);
        all.add(ze, zt);
        if (confident) conf.add(ze, zt);
      }
    }
    if (o.trace) {
      // Gross errors against the estimate's own uncertainty: do they announce themselves?
      std::size_t n_all = 0, n_gross = 0, n_gross_hi = 0, n_hi = 0;
      for (int y = 0; y < est.rows; ++y)
        for (int x = 0; x < est.cols; ++x) {
          const float ze = est.at<float>(y, x), zt = kf_true_depth.at<float>(y, x);
          if (!std::isfinite(ze) || !std::isfinite(zt) || zt > 10.0f) continue;
          const bool gross = std::abs(ze / zt - 1.0) > 0.25;
          const bool hi = std::sqrt(var.at<float>(y, x)) / inv.at<float>(y, x) > 0.1;  // > 10 % relative sigma
          ++n_all;
          n_gross += gross;
          n_hi += hi;
          n_gross_hi += gross && hi;
        }
      std::fprintf(stderr, "    gross %zu of %zu, of which rel-sigma > 10 %%: %zu; all rel-sigma > 10 %%: %zu\n", n_gross,
                   n_all, n_gross_hi, n_hi);
      // Left/right and top/bottom halves: a depth bias between them couples into rotation.
      std::vector<double> q[4];
      for (int y = 0; y < est.rows; ++y)
        for (int x = 0; x < est.cols; ++x) {
          const float ze = est.at<float>(y, x), zt = kf_true_depth.at<float>(y, x);
          if (!std::isfinite(ze) || !std::isfinite(zt) || zt > 10.0f) continue;
          q[x < est.cols / 2 ? 0 : 1].push_back(ze / zt - 1.0);
          q[y < est.rows / 2 ? 2 : 3].push_back(ze / zt - 1.0);
        }
      if (i == o.dump_frame && !o.dump_path.empty()) {
        cv::Mat vis(est.rows, est.cols * 3, CV_8UC1, cv::Scalar(0));
        for (int y = 0; y < est.rows; ++y)
          for (int x = 0; x < est.cols; ++x) {
            const float ze = est.at<float>(y, x), zt = kf_true_depth.at<float>(y, x);
            vis.at<std::uint8_t>(y, x) = cv::saturate_cast<std::uint8_t>(std::isfinite(zt) ? 255 - 20 * zt : 0);
            if (std::isfinite(ze)) vis.at<std::uint8_t>(y, x + est.cols) = cv::saturate_cast<std::uint8_t>(255 - 20 * ze);
            if (std::isfinite(ze) && std::isfinite(zt))
              vis.at<std::uint8_t>(y, x + 2 * est.cols) = cv::saturate_cast<std::uint8_t>(128 + 300 * (ze / zt - 1));
          }
        bool written = true;
        try {
          world::write_png(o.dump_path, vis);  // temporary beside it, then a rename
        } catch (const std::exception& e) {
          written = false;
          std::fprintf(stderr, "    depth dump: %s\n", e.what());
        }
        std::fprintf(stderr, "    depth dump written: %d\n", written ? 1 : 0);
      }
      std::fprintf(stderr, "    depth bias left %.4f right %.4f top %.4f bottom %.4f\n", percentile(q[0], 0.5),
                   percentile(q[1], 0.5), percentile(q[2], 0.5), percentile(q[3], 0.5));
    }
    cov_sum += static_cast<double>(valid) / static_cast<double>(est.total());
    cov_conf_sum += static_cast<double>(valid_conf) / static_cast<double>(est.total());
    ++cov_n;
    if (!ratios.empty()) depth_ratios.push_back(percentile(ratios, 0.5));
  }
  all.finish(rep.bin_1_5, rep.bin_5_10, rep.median_rel_error_10m);
  conf.finish(rep.confident_1_5, rep.confident_5_10, rep.confident_median_rel_error_10m);
  rep.mean_coverage = cov_n > 0 ? cov_sum / static_cast<double>(cov_n) : 0.0;
  rep.confident_coverage = cov_n > 0 ? cov_conf_sum / static_cast<double>(cov_n) : 0.0;
  rep.depth_scale_error = depth_ratios.empty() ? 0.0 : percentile(depth_ratios, 0.5) - 1.0;
  const std::size_t n = true_pos.size(), back = std::min<std::size_t>(n - 1, static_cast<std::size_t>(2.0 * o.frame_rate_hz));
  if (back > 0) {
    const double dt_true = (true_pos[n - 1] - true_pos[n - 1 - back]).norm();
    const double dt_est = (est_pos[n - 1] - est_pos[n - 1 - back]).norm();
    rep.trajectory_scale_error = dt_true > 1e-6 ? dt_est / dt_true - 1.0 : 0.0;
  }
  rep.reinitialisations = vo.counters().reinitialisations;
  rep.keyframes = vo.counters().keyframes;
  rep.gyro_gaps = vo.counters().gyro_gaps;
  rep.scale_folds = vo.counters().scale_folds;
  rep.median_frame_ms = percentile(ms, 0.5);
  rep.p95_frame_ms = percentile(ms, 0.95);
  return rep;
}

namespace {

VoBenchResolution bench_one(const world::Forest& forest, const world::PinholeCamera& cam, const VoBenchOptions& o) {
  world::CameraRenderer renderer(forest, cam);
  DirectVoOptions vo_opt;
  vo_opt.camera = intrinsics(cam);
  sensors::PathSpec path;
  path.speed_mps = o.speed_mps;
  path.duration_s = o.frames / o.frame_rate_hz + 1.0;
  std::vector<cv::Mat> images;
  std::vector<Eigen::Vector3d> positions;
  for (int i = 0; i < o.frames; ++i) {
    const sensors::PathState s = sensors::path_state_at(path, i / o.frame_rate_hz);
    images.push_back(renderer.render(T_world_body(s) * vo_opt.T_body_cam).image_u8);
    positions.push_back(s.p_world_m);
  }
  DirectVo vo(vo_opt);
  std::vector<double> ms, pre, trk, map, reg, hyp;
  for (int i = 0; i < o.frames; ++i) {
    const std::int64_t t = static_cast<std::int64_t>(std::llround(i / o.frame_rate_hz * 1e9));
    // Gyro at 200 Hz: the path is straight and level, the rate is zero.
    for (int k = 0; k < 14; ++k) vo.add_gyro(t - 70'000'000 + k * 5'000'000, Eigen::Vector3d::Zero());
    vo.add_metric_position(t, positions[static_cast<std::size_t>(i)]);
    const auto t0 = std::chrono::steady_clock::now();
    const VoFrameResult fr = vo.process_frame(t, images[static_cast<std::size_t>(i)]);
    const auto t1 = std::chrono::steady_clock::now();
    const semidense::DepthHypotheses h = vo.hypotheses();
    const auto t2 = std::chrono::steady_clock::now();
    (void)h;
    ms.push_back(std::chrono::duration<double, std::milli>(t2 - t0).count());
    hyp.push_back(std::chrono::duration<double, std::milli>(t2 - t1).count());
    pre.push_back(fr.preprocess_ms);
    trk.push_back(fr.tracking_ms);
    map.push_back(fr.mapping_ms);
    reg.push_back(fr.regularize_ms);
  }
  VoBenchResolution r;
  r.width = cam.width_px;
  r.height = cam.height_px;
  r.median_ms = percentile(ms, 0.5);
  r.p95_ms = percentile(ms, 0.95);
  r.fps_at_median = r.median_ms > 0.0 ? 1000.0 / r.median_ms : 0.0;
  r.preprocess_ms = percentile(pre, 0.5);
  r.tracking_ms = percentile(trk, 0.5);
  r.mapping_ms = percentile(map, 0.5);
  r.regularize_ms = percentile(reg, 0.5);
  r.hypotheses_ms = percentile(hyp, 0.5);
  return r;
}

}  // namespace

VoBenchResult run_vo_benchmark(const VoBenchOptions& o) {
  const world::Forest forest = world::generate_forest(world::ForestOptions{});
  VoBenchResult res;
  res.r640 = bench_one(forest, world::PinholeCamera::front_640x480(), o);
  res.r320 = bench_one(forest, {320, 240, 200.0, 200.0, 159.5, 119.5}, o);
  return res;
}

}  // namespace mav::direct_vo::sim
