#include "mav_planner/library.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace mav::planner {

namespace {

constexpr const char* kOptionsName = "planner::LibraryOptions";

/// Largest mother set accepted: bounds the build time (the greedy pick is O(budget * size)).
constexpr double kMaxMotherSize = 200000.0;

void check_in(const char* key, double v, double lo, double hi, bool lower_open = false) {
  config::check_in_range(kOptionsName, key, v, {lo, hi}, lower_open);
}

/// Arc-length steps per segment when spacing_m divides it (else -1).
int steps_per_segment(const LibraryOptions& o) {
  const double q = o.segment_length_m() / o.spacing_m;
  const double r = std::round(q);
  if (r < 1.0 || std::abs(q - r) > 1e-9 * std::max(1.0, q)) return -1;
  return static_cast<int>(r);
}

/// Pose after an arc of length u and curvature kappa from (x, y, yaw) (closed form).
void advance(double kappa, double u, double& x, double& y, double& yaw) {
  if (kappa == 0.0) {
    x += u * std::cos(yaw);
    y += u * std::sin(yaw);
  } else {
    const double yaw1 = yaw + kappa * u;
    x += (std::sin(yaw1) - std::sin(yaw)) / kappa;
    y += (std::cos(yaw) - std::cos(yaw1)) / kappa;
    yaw = yaw1;
  }
}

}  // namespace

double LibraryOptions::kappa_max_per_m() const {
  const double v2 = speed_mps * speed_mps;
  return std::min(kGravityMps2 * std::tan(max_bank_rad) / v2, max_yaw_rate_radps / speed_mps);
}

int LibraryOptions::mother_size() const {
  double n = 1.0;
  for (int k = 0; k < segments; ++k) n *= choices;
  return n > kMaxMotherSize ? -1 : static_cast<int>(n);
}

int LibraryOptions::samples_per_trajectory() const {
  return static_cast<int>(std::lround(length_m / spacing_m)) + 1;
}

void LibraryOptions::validate() const {
  check_in("speed_mps", speed_mps, 0.0, 20.0, true);
  check_in("max_bank_rad", max_bank_rad, 0.0, 1.2, true);
  check_in("max_yaw_rate_radps", max_yaw_rate_radps, 0.0, 10.0, true);
  check_in("segments", segments, 1, 8);
  check_in("choices", choices, 1, 15);
  if (choices % 2 == 0) {
    throw config::ConfigError(kOptionsName, "choices", "an odd integer (the straight line must be a choice)",
                              std::to_string(choices));
  }
  if (mother_size() < 0) {
    throw config::ConfigError(kOptionsName, "choices", "choices^segments <= 200000",
                              std::to_string(choices) + "^" + std::to_string(segments));
  }
  check_in("length_m", length_m, 0.0, 100.0, true);
  check_in("spacing_m", spacing_m, 0.0, length_m, true);
  if (steps_per_segment(*this) < 0) {
    throw config::ConfigError(kOptionsName, "spacing_m",
                              "a number that divides the segment length " + config::format_number(segment_length_m()) + " m",
                              config::format_number(spacing_m));
  }
  if (samples_per_trajectory() > 10000) {
    throw config::ConfigError(kOptionsName, "spacing_m", "at most 10000 samples per trajectory",
                              config::format_number(spacing_m));
  }
  check_in("budget", budget, 1, mother_size());
}

LibraryOptions LibraryOptions::from_config(const config::Node& n) {
  LibraryOptions o;
  if (n.is_null()) return o;
  n.reject_unknown_keys({"speed_mps", "max_bank_rad", "max_yaw_rate_radps", "segments", "choices", "length_m",
                         "spacing_m", "budget"});
  o.speed_mps = n.get_double("speed_mps", o.speed_mps, {1e-6, 20.0});
  o.max_bank_rad = n.get_double("max_bank_rad", o.max_bank_rad, {1e-6, 1.2});
  o.max_yaw_rate_radps = n.get_double("max_yaw_rate_radps", o.max_yaw_rate_radps, {1e-6, 10.0});
  o.segments = static_cast<int>(n.get_int("segments", o.segments, {1, 8}));
  o.choices = static_cast<int>(n.get_int("choices", o.choices, {1, 15}));
  o.length_m = n.get_double("length_m", o.length_m, {1e-6, 100.0});
  o.spacing_m = n.get_double("spacing_m", o.spacing_m, {1e-6, 100.0});
  o.budget = static_cast<int>(n.get_int("budget", o.budget, {1, 200000}));
  o.validate();
  return o;
}

void TrajectoryLibrary::update_derived() {
  const std::size_t n = trajectories.size();
  distance_m.assign(n * n, 0.0);
  min_pairwise_distance_m = n < 2 ? 0.0 : std::numeric_limits<double>::infinity();
  max_reach_m = 0.0;
  for (std::size_t a = 0; a < n; ++a) {
    for (const TrajectorySample& s : trajectories[a].samples) max_reach_m = std::max(max_reach_m, std::hypot(s.x_m, s.y_m));
    for (std::size_t b = a + 1; b < n; ++b) {
      const double d = trajectory_distance_m(trajectories[a], trajectories[b]);
      distance_m[a * n + b] = distance_m[b * n + a] = d;
      min_pairwise_distance_m = std::min(min_pairwise_distance_m, d);
    }
  }
}

LibraryTrajectory make_mother_trajectory(const LibraryOptions& o, int mother_index) {
  const int size = o.mother_size();
  if (mother_index < 0 || mother_index >= size) {
    throw std::out_of_range("planner: mother index " + std::to_string(mother_index) + " outside [0, " +
                            std::to_string(size) + ")");
  }
  const int half = o.max_step();
  const double kappa_max = o.kappa_max_per_m();
  const int per_segment = steps_per_segment(o);
  LibraryTrajectory t;
  t.mother_index = mother_index;
  t.curvature_steps.assign(o.segments, 0);
  int rest = mother_index;
  for (int k = o.segments - 1; k >= 0; --k) {
    t.curvature_steps[k] = rest % o.choices - half;
    rest /= o.choices;
  }
  for (int step : t.curvature_steps) t.curvatures_per_m.push_back(half == 0 ? 0.0 : step * kappa_max / half);

  // Each sample is computed from its segment's start pose in closed form (not chained sample to
  // sample), so the error does not accumulate along the trajectory.
  t.samples.reserve(static_cast<std::size_t>(o.segments) * per_segment + 1);
  t.samples.push_back({});
  double x0 = 0.0, y0 = 0.0, yaw0 = 0.0;
  const double seg_len = o.segment_length_m();
  for (int k = 0; k < o.segments; ++k) {
    const double kappa = t.curvatures_per_m[k];
    for (int j = 1; j <= per_segment; ++j) {
      const double u = seg_len * j / per_segment;
      double x = x0, y = y0, yaw = yaw0;
      advance(kappa, u, x, y, yaw);
      t.samples.push_back({seg_len * k + u, x, y, yaw});
    }
    const TrajectorySample& end = t.samples.back();
    x0 = end.x_m;
    y0 = end.y_m;
    yaw0 = end.yaw_rad;
  }
  return t;
}

std::vector<LibraryTrajectory> build_mother_set(const LibraryOptions& options) {
  options.validate();
  std::vector<LibraryTrajectory> set;
  const int n = options.mother_size();
  set.reserve(n);
  for (int m = 0; m < n; ++m) set.push_back(make_mother_trajectory(options, m));
  return set;
}

int straight_mother_index(const LibraryOptions& o) {
  int m = 0;
  for (int k = 0; k < o.segments; ++k) m = m * o.choices + o.max_step();
  return m;
}

double trajectory_distance_m(const LibraryTrajectory& a, const LibraryTrajectory& b) {
  if (a.samples.size() != b.samples.size() || a.samples.empty()) {
    throw std::invalid_argument("planner: trajectory_distance_m needs equal, non-zero sample counts (got " +
                                std::to_string(a.samples.size()) + " and " + std::to_string(b.samples.size()) + ")");
  }
  double sum = 0.0;
  for (std::size_t k = 0; k < a.samples.size(); ++k) {
    sum += std::hypot(a.samples[k].x_m - b.samples[k].x_m, a.samples[k].y_m - b.samples[k].y_m);
  }
  return sum / static_cast<double>(a.samples.size());
}

double min_pairwise_distance_m(const std::vector<LibraryTrajectory>& set, const std::vector<int>& picks) {
  if (picks.size() < 2) return 0.0;
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < picks.size(); ++i) {
    for (std::size_t j = i + 1; j < picks.size(); ++j) {
      best = std::min(best, trajectory_distance_m(set.at(picks[i]), set.at(picks[j])));
    }
  }
  return best;
}

std::vector<int> max_dispersion_select(const std::vector<LibraryTrajectory>& set, int first, int budget) {
  const int n = static_cast<int>(set.size());
  if (first < 0 || first >= n) {
    throw std::out_of_range("planner: max_dispersion_select first index " + std::to_string(first) + " outside [0, " +
                            std::to_string(n) + ")");
  }
  if (budget < 1 || budget > n) {
    throw std::invalid_argument("planner: max_dispersion_select budget " + std::to_string(budget) + " outside [1, " +
                                std::to_string(n) + "]");
  }
  // min_dist[j]: distance of j to the nearest pick so far; updated with each new pick, so the
  // whole selection is O(budget * n * samples).
  std::vector<double> min_dist(n, std::numeric_limits<double>::infinity());
  std::vector<char> picked(n, 0);
  std::vector<int> picks;
  picks.reserve(budget);
  int next = first;
  for (;;) {
    picks.push_back(next);
    picked[next] = 1;
    if (static_cast<int>(picks.size()) == budget) break;
    const LibraryTrajectory& p = set[next];
    int best = -1;
    double best_d = -1.0;
    for (int j = 0; j < n; ++j) {
      if (picked[j]) continue;
      min_dist[j] = std::min(min_dist[j], trajectory_distance_m(p, set[j]));
      // Strictly larger by more than 1e-12 m: mirror-image pairs tie up to rounding, and the
      // lower index must win on every machine.
      if (min_dist[j] > best_d + 1e-12) {
        best_d = min_dist[j];
        best = j;
      }
    }
    next = best;
  }
  return picks;
}

TrajectoryLibrary build_library(const LibraryOptions& options) {
  options.validate();
  const std::vector<LibraryTrajectory> mother = build_mother_set(options);
  TrajectoryLibrary lib;
  lib.options = options;
  lib.kappa_max_per_m = options.kappa_max_per_m();
  lib.mother_size = static_cast<int>(mother.size());
  lib.mother_indices = max_dispersion_select(mother, straight_mother_index(options), options.budget);
  for (int m : lib.mother_indices) lib.trajectories.push_back(mother[m]);
  lib.update_derived();
  return lib;
}

}  // namespace mav::planner
