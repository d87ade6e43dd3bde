// Prints the VO figures for one rendered flight:
//   direct_vo_flight_probe [path-spec] [width] [imu_prior 0|1] [rotation_prior_sigma_rad | bench]
// e.g. direct_vo_flight_probe straight:speed=1.5,duration=10 640 1
#include <cstdio>
#include <cstdlib>
#include <string>

#include "mav_direct_vo/sim/vo_flight.hpp"

int main(int argc, char** argv) {
  using namespace mav::direct_vo::sim;
  if (argc > 4 && std::string(argv[4]) == "bench") {
    const VoBenchResult b = run_vo_benchmark({});
    for (const VoBenchResolution& r : {b.r640, b.r320}) {
      std::printf("bench %dx%d: median %.2f ms p95 %.2f ms (%.0f fps); stages pre %.2f track %.2f map %.2f reg %.2f hyp %.2f\n",
                  r.width, r.height, r.median_ms, r.p95_ms, r.fps_at_median, r.preprocess_ms, r.tracking_ms,
                  r.mapping_ms, r.regularize_ms, r.hypotheses_ms);
    }
    return 0;
  }
  VoFlightOptions o;
  o.path = mav::sensors::PathSpec::parse(argc > 1 ? argv[1] : "straight:speed=1.5,duration=10");
  const int w = argc > 2 ? std::atoi(argv[2]) : 640;
  if (w == 320) o.camera = {320, 240, 200.0, 200.0, 159.5, 119.5};
  o.vo.use_imu_prior = argc > 3 ? std::atoi(argv[3]) != 0 : true;
  // argv[4]: rotation-prior sigma, rad (0 = the seed's initial-guess-only use, the default).
  if (argc > 4) o.vo.imu_rotation_prior_sigma_rad = std::atof(argv[4]);
  if (const char* c = std::getenv("MAV_VO_INIT_COVERAGE")) o.vo.init_min_coverage = std::atof(c);
  if (const char* c = std::getenv("MAV_VO_FINEST")) o.vo.tracker.finest_level = std::atoi(c);
  if (const char* c = std::getenv("MAV_VO_MAXPTS")) o.vo.tracker.max_points_per_level = std::atoi(c);
  // MAV_VO_SCALE="interval_frames,window,alpha" for tuning the scale rule.
  if (const char* c = std::getenv("MAV_VO_SCALE")) {
    std::sscanf(c, "%d,%d,%lf", &o.vo.scale_interval_frames, &o.vo.scale.window, &o.vo.scale.lowpass_alpha);
  }
  // MAV_VO_TRACE: a line per frame; MAV_VO_DUMP=<frame> MAV_VO_DUMP_FILE=<png>: depth picture.
  if (const char* q = std::getenv("MAV_VO_JPEG")) o.jpeg_quality = std::atoi(q);
  if (const char* b = std::getenv("MAV_VO_PRIOR")) o.vo.imu_rotation_prior_sigma_rad = std::atof(b);
  if (const char* f = std::getenv("MAV_VO_FOLD")) o.vo.fold_scale_into_map = std::atoi(f) != 0;
  o.trace = std::getenv("MAV_VO_TRACE") != nullptr;
  o.trace_keyframes = std::getenv("MAV_VO_TRACE_KF") != nullptr;
  if (const char* d = std::getenv("MAV_VO_DUMP")) o.dump_frame = std::atoi(d);
  if (const char* f = std::getenv("MAV_VO_DUMP_FILE")) o.dump_path = f;
  const VoFlightReport r = run_vo_flight(o);
  std::printf("frames %zu tracked %zu lost %zu init %zu reinit %llu keyframes %llu gyro_gaps %llu\n", r.frames, r.tracked,
              r.lost, r.initialising, (unsigned long long)r.reinitialisations, (unsigned long long)r.keyframes,
              (unsigned long long)r.gyro_gaps);
  std::printf("distance %.2f m, final pos err %.3f m (%.2f %%), max %.3f m, rot err %.2f deg\n", r.distance_m,
              r.final_position_error_m, 100.0 * r.final_position_error_m / std::max(r.distance_m, 1e-9),
              r.max_position_error_m, r.final_rotation_error_deg);
  std::printf("scale %.4f, trajectory scale err %.2f %%, depth scale err %.2f %%\n", r.final_scale,
              100 * r.trajectory_scale_error, 100 * r.depth_scale_error);
  std::printf("depth [1,5) rmse %.3f m (n %zu, med rel %.3f); [5,10) rmse %.3f m (n %zu); med rel <10 m %.3f; coverage %.3f\n",
              r.bin_1_5.rmse_m, r.bin_1_5.samples, r.bin_1_5.median_rel_error, r.bin_5_10.rmse_m, r.bin_5_10.samples,
              r.median_rel_error_10m, r.mean_coverage);
  std::printf("gross (>25 %%) share [1,5) %.4f, rmse without %.3f m; [5,10) %.4f, rmse without %.3f m\n",
              r.bin_1_5.gross_fraction, r.bin_1_5.rmse_without_gross_m, r.bin_5_10.gross_fraction,
              r.bin_5_10.rmse_without_gross_m);
  std::printf("confident (sigma <= 10 %%): [1,5) rmse %.3f m (n %zu); [5,10) rmse %.3f m (n %zu); med rel <10 m %.3f; coverage %.3f\n",
              r.confident_1_5.rmse_m, r.confident_1_5.samples, r.confident_5_10.rmse_m, r.confident_5_10.samples,
              r.confident_median_rel_error_10m, r.confident_coverage);
  std::printf("frame time median %.2f ms p95 %.2f ms\n", r.median_frame_ms, r.p95_frame_ms);
  return 0;
}
