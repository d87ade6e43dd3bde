// `mav bench vo` and `mav bench controller`: the per-step cost of the flight software's
// algorithm libraries on one core (the issues' speed targets; docs/results.md).
#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <string>

#include "bench_command.hpp"
#include "mav_controller/step_benchmark.hpp"
#include "mav_direct_vo/sim/vo_flight.hpp"
#include "mav_evaluation/percentiles.hpp"

namespace mav::tools {

namespace {

struct VoBenchFlags {
  direct_vo::sim::VoBenchOptions options;
  /// OpenCV's pool for the depth map's candidate ranges and row bands: 1 = one thread (the
  /// per-core cost), 0 = every core (what the direct_vo component runs with).
  int threads = 1;
  bool json = false;
};

struct ControllerBenchFlags {
  int steps = 20000;
  int points = 200;
  bool json = false;
};

nlohmann::ordered_json resolution_json(const direct_vo::sim::VoBenchResolution& r) {
  return {{"width", r.width},           {"height", r.height},           {"median_ms", r.median_ms},
          {"p95_ms", r.p95_ms},         {"frames_per_s", r.fps_at_median}, {"preprocess_ms", r.preprocess_ms},
          {"tracking_ms", r.tracking_ms}, {"mapping_ms", r.mapping_ms},   {"regularize_ms", r.regularize_ms},
          {"hypotheses_ms", r.hypotheses_ms}};
}

int run_vo_bench(const VoBenchFlags& flags) {
  cv::setNumThreads(flags.threads == 0 ? -1 : flags.threads);  // -1: OpenCV's default, every core
  const std::string threads = flags.threads == 0 ? "every core" : flags.threads == 1 ? "one thread" : std::to_string(flags.threads) + " threads";
  std::cerr << "rendering " << flags.options.frames << " frames per resolution, then timing the VO on " << threads
            << "...\n";
  const direct_vo::sim::VoBenchResult r = direct_vo::sim::run_vo_benchmark(flags.options);
  if (flags.json) {
    std::cout << nlohmann::ordered_json{{"frames", flags.options.frames},
                                        {"threads", flags.threads},
                                        {"r640x480", resolution_json(r.r640)},
                                        {"r320x240", resolution_json(r.r320)}}
                     .dump(2)
              << std::endl;
    return 0;
  }
  for (const auto* res : {&r.r640, &r.r320}) {
    std::printf(
        "direct VO per frame at %dx%d, %s: median %.2f ms (%.1f frames/s), p95 %.2f ms  "
        "[undistort+pyramid %.2f, tracking %.2f, depth update %.2f, regularisation %.2f, hypotheses %.2f ms]\n",
        res->width, res->height, threads.c_str(), res->median_ms, res->fps_at_median, res->p95_ms, res->preprocess_ms,
        res->tracking_ms, res->mapping_ms, res->regularize_ms, res->hypotheses_ms);
  }
  return 0;
}

int run_controller_bench(const ControllerBenchFlags& flags) {
  controller::StepBenchmark bench(flags.points);
  for (int i = 0; i < 2000; ++i) bench.step_once();  // warm up
  // Timed in batches of 100 steps so the percentile describes steps, not the clock's resolution.
  std::vector<double> per_step_us;
  double sink = 0.0;
  for (int b = 0; b < flags.steps / 100; ++b) {
    const auto start = std::chrono::steady_clock::now();
    for (int i = 0; i < 100; ++i) sink += bench.step_once();
    per_step_us.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count() /
                          100.0);
  }
  const double median = evaluation::median(per_step_us), p99 = evaluation::percentile(per_step_us, 0.99);
  if (flags.json) {
    std::cout << nlohmann::ordered_json{{"steps", flags.steps},
                                        {"trajectory_points", flags.points},
                                        {"us_per_step_median", median},
                                        {"us_per_step_p99", p99},
                                        {"checksum", sink}}
                     .dump(2)
              << std::endl;
    return 0;
  }
  std::printf("controller step (pure pursuit on %d points + LQR + wind update): median %.2f us, p99 %.2f us (%d steps)\n",
              flags.points, median, p99, flags.steps);
  return 0;
}

}  // namespace

void register_flight_software_benchmarks(CLI::App& bench) {
  auto vo = std::make_shared<VoBenchFlags>();
  CLI::App* v = bench.add_subcommand(
      "vo", "direct VO per frame (tracking, depth update, regularisation, three hypotheses) at 640x480 and 320x240");
  v->add_option("--frames", vo->options.frames, "frames per resolution")->check(CLI::Range(5, 10000))->capture_default_str();
  v->add_option("--threads", vo->threads, "threads of the depth map's parallel stages: 1 = one core, 0 = every core")
      ->check(CLI::Range(0, 64))
      ->capture_default_str();
  v->add_flag("--json", vo->json, "machine-readable output");
  v->final_callback([vo] { throw CLI::RuntimeError(run_vo_bench(*vo)); });

  auto ctl = std::make_shared<ControllerBenchFlags>();
  CLI::App* c = bench.add_subcommand("controller", "one controller step: pure pursuit + LQR + wind update");
  c->add_option("--steps", ctl->steps, "timed steps")->check(CLI::Range(100, 100000000))->capture_default_str();
  c->add_option("--points", ctl->points, "trajectory points")->check(CLI::Range(2, 100000))->capture_default_str();
  c->add_flag("--json", ctl->json, "machine-readable output");
  c->final_callback([ctl] { throw CLI::RuntimeError(run_controller_bench(*ctl)); });
}

}  // namespace mav::tools
