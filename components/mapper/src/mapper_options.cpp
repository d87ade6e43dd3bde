#include "mav_mapper/mapper_options.hpp"

#include <cmath>
#include <functional>
#include <string>

namespace mav::mapper {

namespace {

const char* const kOwner = "mapper::MapperOptions";

// Ranges shared by validate() and from_config().
constexpr config::Range kResolution{0.01, 5.0};
constexpr config::Range kProbHit{0.5, 0.999};  // (0.5, ...]: a hit must raise occupancy
constexpr config::Range kProbMiss{0.001, 0.5};  // [..., 0.5): a miss must lower it
constexpr config::Range kClampMin{0.001, 0.5};
constexpr config::Range kClampMax{0.5, 0.999};
constexpr config::Range kMaxRange{0.5, 100.0};
constexpr config::Range kMinRange{0.0, 100.0};
constexpr config::Range kStride{1, 64};
constexpr config::Range kMinHeight{-1000.0, 1000.0};
constexpr config::Range kWindow{0.5, 1000.0};

using Fail = std::function<void(const std::string& key, const std::string& expected, const std::string& got)>;

void check_range(const Fail& fail, const std::string& key, double v, config::Range r, bool lower_open = false,
                 bool upper_open = false) {
  const bool ok = std::isfinite(v) && (lower_open ? v > r.min : v >= r.min) && (upper_open ? v < r.max : v <= r.max);
  if (ok) return;
  std::string expected = "a number in " + config::describe(r);
  if (lower_open) expected[expected.find('[')] = '(';
  if (upper_open) expected.back() = ')';
  fail(key, expected, config::format_number(v));
}

/// Every check of validate(); `fail` throws.
void check_all(const MapperOptions& o, const Fail& fail) {
  const auto num = [](double v) { return config::format_number(v); };
  check_range(fail, "resolution_m", o.resolution_m, kResolution);
  check_range(fail, "prob_hit", o.prob_hit, kProbHit, /*lower_open=*/true);
  check_range(fail, "prob_miss", o.prob_miss, kProbMiss, false, /*upper_open=*/true);
  check_range(fail, "clamping_min", o.clamping_min, kClampMin);
  check_range(fail, "clamping_max", o.clamping_max, kClampMax);
  if (o.clamping_min >= o.clamping_max) {
    fail("clamping_min", "below clamping_max (" + num(o.clamping_max) + ")", num(o.clamping_min));
  }
  check_range(fail, "max_range_m", o.max_range_m, kMaxRange);
  check_range(fail, "min_range_m", o.min_range_m, kMinRange);
  if (o.min_range_m >= o.max_range_m) {
    fail("min_range_m", "below max_range_m (" + num(o.max_range_m) + ")", num(o.min_range_m));
  }
  if (o.max_range_m / o.resolution_m > MapperOptions::kMaxRangeVoxels) {
    fail("max_range_m",
         "at most " + num(MapperOptions::kMaxRangeVoxels) + " voxels of resolution_m (" +
             num(MapperOptions::kMaxRangeVoxels * o.resolution_m) + " m)",
         num(o.max_range_m));
  }
  check_range(fail, "pixel_stride", o.pixel_stride, kStride);
  check_range(fail, "min_point_height_w_m", o.min_point_height_w_m, kMinHeight);
  check_range(fail, "min_hit_support_fraction", o.min_hit_support_fraction, config::Range{0.0, 1.0});
  check_range(fail, "window_half_xy_m", o.window_half_xy_m, kWindow);
  check_range(fail, "window_half_z_m", o.window_half_z_m, kWindow);
}

}  // namespace

void MapperOptions::validate() const {
  check_all(*this, [](const std::string& key, const std::string& expected, const std::string& got) {
    throw config::ConfigError(kOwner, key, expected, got);
  });
}

MapperOptions MapperOptions::from_config(const config::Node& n) {
  MapperOptions o;
  if (n.is_null()) return o;
  n.reject_unknown_keys({"resolution_m", "prob_hit", "prob_miss", "clamping_min", "clamping_max", "max_range_m",
                         "min_range_m", "pixel_stride", "min_point_height_w_m", "min_hit_support_fraction", "window_half_xy_m",
                         "window_half_z_m", "memory"});
  o.resolution_m = n.get_double("resolution_m", o.resolution_m, kResolution);
  o.prob_hit = n.get_double("prob_hit", o.prob_hit, kProbHit);
  o.prob_miss = n.get_double("prob_miss", o.prob_miss, kProbMiss);
  o.clamping_min = n.get_double("clamping_min", o.clamping_min, kClampMin);
  o.clamping_max = n.get_double("clamping_max", o.clamping_max, kClampMax);
  o.max_range_m = n.get_double("max_range_m", o.max_range_m, kMaxRange);
  o.min_range_m = n.get_double("min_range_m", o.min_range_m, kMinRange);
  o.pixel_stride = static_cast<int>(n.get_int("pixel_stride", o.pixel_stride, kStride));
  o.min_point_height_w_m = n.get_double("min_point_height_w_m", o.min_point_height_w_m, kMinHeight);
  o.min_hit_support_fraction =
      n.get_double("min_hit_support_fraction", o.min_hit_support_fraction, config::Range{0.0, 1.0});
  o.window_half_xy_m = n.get_double("window_half_xy_m", o.window_half_xy_m, kWindow);
  o.window_half_z_m = n.get_double("window_half_z_m", o.window_half_z_m, kWindow);
  o.memory = n.get_bool("memory", o.memory);
  // The open bounds and the cross-field checks, reported with the file and key path.
  check_all(o, [&n](const std::string& key, const std::string& expected, const std::string& got) {
    n.fail(key, expected, got);
  });
  return o;
}

}  // namespace mav::mapper
