#pragma once
// `mav bench ...`: benchmarks that print their figures (never run as tests).
namespace CLI {
class App;
}

namespace mav::tools {

void register_bench_command(CLI::App& app);
/// `mav bench vo|controller` under `bench` (bench_flight_software.cpp).
void register_flight_software_benchmarks(CLI::App& bench);
/// `mav bench mapper|planner` under `bench` (bench_base_station.cpp).
void register_base_station_benchmarks(CLI::App& bench);

}  // namespace mav::tools
