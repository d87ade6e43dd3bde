#include "bench_command.hpp"
#include "bench_link.hpp"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <iostream>

#include "dds_latency.hpp"
#include "mav_runtime/process_stats.hpp"
#include "mav_sim/simulation.hpp"
#include "mav_world/forest.hpp"
#include "mav_world/render_bench.hpp"
#include "security_command.hpp"

namespace mav::tools {

namespace {

struct DdsBenchFlags {
  std::vector<std::string> transports = {"shm", "udp"};
  std::size_t samples = 1000;
  std::size_t warmup = 100;
  std::size_t rounds = 5;
  int domain_id = 0;
  std::string qos_file;
  bool json = false;
  std::string security_dir;  // set: plain against secured participants instead of raw against wrapper
};

/// `bench dds --security DIR`: each stream without and with DDS Security, side by side.
int run_secured_dds_bench(const DdsBenchFlags& flags) {
  SecurityBenchOptions o;
  o.security_dir = flags.security_dir;
  o.transports = flags.transports;
  o.domain_id = flags.domain_id;
  o.samples = flags.samples;
  o.warmup = flags.warmup;
  o.rounds = flags.rounds;
  o.qos_file = flags.qos_file;
  const std::vector<SecurityBenchRow> rows = run_security_bench(o);
  if (flags.json) {
    nlohmann::ordered_json out = nlohmann::ordered_json::array();
    auto side = [](const SecurityBenchRow::Side& s) {
      return nlohmann::ordered_json{{"samples", s.samples}, {"lost", s.lost},       {"p50_us", s.p50_us},
                                    {"p95_us", s.p95_us},   {"p99_us", s.p99_us}, {"cpu_us_per_message", s.cpu_us_per_message}};
    };
    for (const auto& r : rows) {
      out.push_back({{"message", r.message}, {"direction", r.direction}, {"transport", r.transport},
                     {"protection", r.protection}, {"payload_bytes", r.payload_bytes},
                     {"plain", side(r.plain)}, {"secured", side(r.secured)}});
    }
    std::cout << out.dump(2) << std::endl;
    return 0;
  }
  std::printf("%-20s %-22s %-4s %-8s %8s | %9s %9s | %9s %9s | %9s %9s | %s\n", "message", "direction", "tr.",
              "data", "bytes", "p50 plain", "p50 sec", "p95 plain", "p95 sec", "cpu plain", "cpu sec", "lost");
  for (const auto& r : rows) {
    std::printf("%-20s %-22s %-4s %-8s %8zu | %9.1f %9.1f | %9.1f %9.1f | %9.1f %9.1f | %zu/%zu\n", r.message.c_str(),
                r.direction.c_str(), r.transport.c_str(), r.protection.c_str(), r.payload_bytes, r.plain.p50_us,
                r.secured.p50_us, r.plain.p95_us, r.secured.p95_us, r.plain.cpu_us_per_message,
                r.secured.cpu_us_per_message, r.plain.lost, r.secured.lost);
  }
  std::printf("one-way latency [us] writer -> reader callback and process CPU [us] per message (both participants, every "
              "thread); %zu rounds x %zu messages per side (after %zu warm-up each); data = the governance's "
              "protection of the topic\n",
              flags.rounds, flags.samples, flags.warmup);
  return 0;
}

int run_dds_bench(const DdsBenchFlags& flags) {
  if (!flags.security_dir.empty()) return run_secured_dds_bench(flags);
  std::vector<runtime::bench::LatencyResult> results;
  for (const auto& t : flags.transports) {
    runtime::bench::DdsLatencyOptions o;
    o.transport = runtime::parse_transport(t);
    o.domain_id = flags.domain_id;
    o.samples = flags.samples;
    o.warmup = flags.warmup;
    o.rounds = flags.rounds;
    o.qos_file = flags.qos_file;
    for (auto& r : runtime::bench::run_dds_latency(o)) results.push_back(r);
  }
  // Wrapper overhead: median of the wrapper against the raw median of the same case.
  auto overhead_pct = [&](const runtime::bench::LatencyResult& w) {
    for (const auto& r : results) {
      if (r.path == "raw" && r.message == w.message && r.transport == w.transport && r.p50_us > 0) {
        return 100.0 * (w.p50_us - r.p50_us) / r.p50_us;
      }
    }
    return 0.0;
  };
  if (flags.json) {
    nlohmann::ordered_json out = nlohmann::ordered_json::array();
    for (const auto& r : results) {
      nlohmann::ordered_json row = {{"message", r.message}, {"path", r.path},     {"transport", r.transport},
                                    {"payload_bytes", r.payload_bytes},           {"samples", r.samples},
                                    {"lost", r.lost},       {"p50_us", r.p50_us}, {"p90_us", r.p90_us},
                                    {"p99_us", r.p99_us},   {"mean_us", r.mean_us}};
      if (r.path == "wrapper") row["median_overhead_pct"] = overhead_pct(r);
      out.push_back(row);
    }
    std::cout << out.dump(2) << std::endl;
    return 0;
  }
  std::printf("%-22s %-9s %-9s %10s %10s %10s %8s %s\n", "message", "transport", "path", "p50 [us]", "p90 [us]",
              "p99 [us]", "lost", "median vs raw");
  for (const auto& r : results) {
    std::printf("%-22s %-9s %-9s %10.1f %10.1f %10.1f %8zu", r.message.c_str(), r.transport.c_str(), r.path.c_str(),
                r.p50_us, r.p90_us, r.p99_us, r.lost);
    if (r.path == "wrapper") std::printf(" %+.1f %%", overhead_pct(r));
    std::printf("\n");
  }
  std::printf("one-way latency = round trip / 2; %zu rounds x %zu round trips per row (after %zu warm-up each)\n",
              flags.rounds, flags.samples, flags.warmup);
  return 0;
}

struct RenderBenchFlags {
  world::RenderBenchOptions options;
  bool json = false;
};

int run_render_bench(const RenderBenchFlags& flags) {
  std::cerr << "bench render: " << flags.options.frames << " frames of " << flags.options.camera.width_px << "x"
            << flags.options.camera.height_px << " in the " << flags.options.preset
            << "-density forest on " << (flags.options.render.multithreaded ? "every core" : "one thread") << "..."
            << std::endl;
  const world::RenderBenchResult r = world::bench_render(flags.options);
  if (flags.json) {
    nlohmann::ordered_json out = {{"frames", r.frames},           {"width", r.width},
                                  {"height", r.height},           {"trees", r.trees},
                                  {"ms_per_frame", r.ms_per_frame}, {"fps", r.fps},
                                  {"ms_min_frame", r.ms_min_frame}, {"ms_max_frame", r.ms_max_frame},
                                  {"visible_trees_mean", r.visible_trees_mean}};
    std::cout << out.dump(2) << std::endl;
    return 0;
  }
  std::printf("render %dx%d, %s forest (%zu trees, %.0f visible per frame): %.2f ms/frame (min %.2f, max %.2f) = %.1f frames/s on %s, depth included\n",
              r.width, r.height, flags.options.preset.c_str(), r.trees, r.visible_trees_mean, r.ms_per_frame,
              r.ms_min_frame, r.ms_max_frame, r.fps, flags.options.render.multithreaded ? "every core" : "one core");
  return 0;
}

struct PhysicsBenchFlags {
  double seconds = 60.0;
  std::string preset = "high";
  bool json = false;
};

int run_physics_bench(const PhysicsBenchFlags& flags) {
  world::ForestOptions fo;
  fo.preset = flags.preset;
  sim::SimulationOptions so;
  so.wind.gusts.enabled = true;
  so.wind.dryden.enabled = true;
  sim::Simulation simulation(so, world::generate_forest(fo));
  const auto steps = static_cast<std::size_t>(flags.seconds * so.truth_rate_hz);
  const auto start = std::chrono::steady_clock::now();
  for (std::size_t i = 0; i < steps; ++i) simulation.advance();
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const double physics_steps = static_cast<double>(steps) * so.physics_steps_per_truth();
  const double us_per_step = 1e6 * wall_s / physics_steps;
  if (flags.json) {
    nlohmann::ordered_json out = {{"simulated_s", flags.seconds}, {"wall_s", wall_s},
                                  {"physics_rate_hz", so.physics_rate_hz}, {"us_per_physics_step", us_per_step},
                                  {"real_time_factor", flags.seconds / wall_s}};
    std::cout << out.dump(2) << std::endl;
    return 0;
  }
  std::printf("physics (rigid body + autopilot + gusts + Dryden + contacts) at %.0f Hz: %.3f us per step, "
              "%.0f s simulated in %.3f s = x%.0f real time on one core\n",
              so.physics_rate_hz, us_per_step, flags.seconds, wall_s, flags.seconds / wall_s);
  return 0;
}

}  // namespace

void register_bench_command(CLI::App& app) {
  CLI::App* bench = app.add_subcommand("bench", "benchmarks that print their figures");
  bench->require_subcommand(1);
  auto flags = std::make_shared<DdsBenchFlags>();
  CLI::App* dds = bench->add_subcommand(
      "dds", "latency of a 640x480 mono image and a state message, runtime wrappers vs raw Fast DDS");
  dds->add_option("--transport", flags->transports, "transports to measure")
      ->check(CLI::IsMember({"shm", "udp"}))->capture_default_str();
  dds->add_option("--samples", flags->samples, "measured round trips per case")->capture_default_str();
  dds->add_option("--warmup", flags->warmup, "discarded round trips per case")->capture_default_str();
  dds->add_option("--rounds", flags->rounds, "raw/wrapper alternations; samples pooled")->check(CLI::Range(1, 100))
      ->capture_default_str();
  dds->add_option("--domain", flags->domain_id, "DDS domain id")->check(CLI::Range(0, 230))->capture_default_str();
  dds->add_option("--qos", flags->qos_file, "Fast DDS XML profiles");
  dds->add_flag("--json", flags->json, "machine-readable output");
  dds->add_option("--security", flags->security_dir,
                  "DDS Security set (`mav security init`): measure every stream plain and secured (identities "
                  "vehicle and base_station) side by side, one-way, with CPU per message")
      ->check(CLI::ExistingDirectory);
  dds->final_callback([flags] { throw CLI::RuntimeError(run_dds_bench(*flags)); });

  auto render = std::make_shared<RenderBenchFlags>();
  CLI::App* r = bench->add_subcommand("render", "front-camera ray casting (image + depth) through the forest, one core");
  r->add_option("--frames", render->options.frames, "timed frames")->capture_default_str();
  r->add_option("--preset", render->options.preset, "forest density")->check(CLI::IsMember({"high", "low"}))
      ->capture_default_str();
  r->add_option("--width", render->options.camera.width_px, "pixels")->capture_default_str();
  r->add_option("--height", render->options.camera.height_px, "pixels")->capture_default_str();
  r->add_flag("--multithreaded", render->options.render.multithreaded,
              "shade the rows on every core, as the sensors component does (default: one core)");
  r->add_flag("--json", render->json, "machine-readable output");
  r->final_callback([render] {
    // Keep the principal point centred when the size changes.
    render->options.camera.cx_px = 0.5 * (render->options.camera.width_px - 1);
    render->options.camera.cy_px = 0.5 * (render->options.camera.height_px - 1);
    throw CLI::RuntimeError(run_render_bench(*render));
  });

  auto physics = std::make_shared<PhysicsBenchFlags>();
  CLI::App* ph = bench->add_subcommand("physics", "simulator physics step cost (rigid body, autopilot, wind, contacts)");
  ph->add_option("--seconds", physics->seconds, "simulated seconds")->capture_default_str();
  ph->add_option("--preset", physics->preset, "forest density")->check(CLI::IsMember({"high", "low"}))
      ->capture_default_str();
  ph->add_flag("--json", physics->json, "machine-readable output");
  ph->final_callback([physics] { throw CLI::RuntimeError(run_physics_bench(*physics)); });

  register_flight_software_benchmarks(*bench);
  register_base_station_benchmarks(*bench);
  register_link_benchmark(*bench);
}

}  // namespace mav::tools
