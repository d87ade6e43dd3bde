#include "mav_world/render_options.hpp"

#include <cmath>

#include "option_check.hpp"

namespace mav::world {

namespace {

void check_render(const RenderOptions& o, const detail::FailFn& fail) {
  using detail::check;
  check(fail, std::isfinite(o.sun_azimuth_rad) && std::abs(o.sun_azimuth_rad) <= 10.0, "sun_azimuth_rad",
        "a number in [-10, 10]", o.sun_azimuth_rad);
  check(fail, o.sun_elevation_rad >= 0.0 && o.sun_elevation_rad <= 1.5708, "sun_elevation_rad",
        "a number in [0, pi/2]", o.sun_elevation_rad);
  check(fail, o.ambient >= 0.0 && o.ambient <= 1.0, "ambient", "a number in [0, 1]", o.ambient);
  check(fail, o.bark_albedo >= 0.0 && o.bark_albedo <= 1.0, "bark_albedo", "a number in [0, 1]", o.bark_albedo);
  check(fail, o.ground_albedo >= 0.0 && o.ground_albedo <= 1.0, "ground_albedo", "a number in [0, 1]",
        o.ground_albedo);
  check(fail, o.texture_contrast >= 0.0 && o.texture_contrast <= 1.0, "texture_contrast", "a number in [0, 1]",
        o.texture_contrast);
  check(fail, o.sky_horizon_intensity >= 0.0 && o.sky_horizon_intensity <= 255.0, "sky_horizon_intensity",
        "a number in [0, 255]", o.sky_horizon_intensity);
  check(fail, o.sky_zenith_intensity >= 0.0 && o.sky_zenith_intensity <= 255.0, "sky_zenith_intensity",
        "a number in [0, 255]", o.sky_zenith_intensity);
  check(fail, o.fog_distance_m == 0.0 || (o.fog_distance_m >= 1.0 && o.fog_distance_m <= 1e5), "fog_distance_m",
        "0 (no fog) or a number in [1, 1e5]", o.fog_distance_m);
  check(fail, o.max_range_m >= 1.0 && o.max_range_m <= 2000.0, "max_range_m", "a number in [1, 2000]", o.max_range_m);
  check(fail, o.near_m >= 1e-3 && o.near_m <= 10.0 && o.near_m < o.max_range_m, "near_m",
        "a number in [0.001, 10] below max_range_m", o.near_m);
  check(fail, o.exposure_gain > 0.0 && o.exposure_gain <= 16.0, "exposure_gain", "a number in (0, 16]",
        o.exposure_gain);
  check(fail, o.noise_sigma >= 0.0 && o.noise_sigma <= 64.0, "noise_sigma", "a number in [0, 64]", o.noise_sigma);
  check(fail, o.blur_sigma_px == 0.0 || (o.blur_sigma_px >= 0.1 && o.blur_sigma_px <= 5.0), "blur_sigma_px",
        "0 (off) or a number in [0.1, 5]", o.blur_sigma_px);
}

}  // namespace

void RenderOptions::validate() const { check_render(*this, detail::fail_for_struct("world::RenderOptions")); }

RenderOptions RenderOptions::from_config(const config::Node& node) {
  RenderOptions o;
  if (node.is_null()) return o;
  node.reject_unknown_keys({"sun_azimuth_rad", "sun_elevation_rad", "ambient", "bark_albedo", "ground_albedo",
                            "texture_contrast", "sky_horizon_intensity", "sky_zenith_intensity", "fog_distance_m",
                            "max_range_m", "near_m", "exposure_gain", "noise_sigma", "noise_seed", "blur_sigma_px",
                            "output_obstacle_ids", "multithreaded"});
  o.sun_azimuth_rad = node.get_double("sun_azimuth_rad", o.sun_azimuth_rad);
  o.sun_elevation_rad = node.get_double("sun_elevation_rad", o.sun_elevation_rad);
  o.ambient = node.get_double("ambient", o.ambient);
  o.bark_albedo = node.get_double("bark_albedo", o.bark_albedo);
  o.ground_albedo = node.get_double("ground_albedo", o.ground_albedo);
  o.texture_contrast = node.get_double("texture_contrast", o.texture_contrast);
  o.sky_horizon_intensity = node.get_double("sky_horizon_intensity", o.sky_horizon_intensity);
  o.sky_zenith_intensity = node.get_double("sky_zenith_intensity", o.sky_zenith_intensity);
  o.fog_distance_m = node.get_double("fog_distance_m", o.fog_distance_m);
  o.max_range_m = node.get_double("max_range_m", o.max_range_m);
  o.near_m = node.get_double("near_m", o.near_m);
  o.exposure_gain = node.get_double("exposure_gain", o.exposure_gain);
  o.noise_sigma = node.get_double("noise_sigma", o.noise_sigma);
  o.noise_seed = static_cast<std::uint64_t>(node.get_int("noise_seed", 1, {0.0, 9007199254740992.0}));
  o.blur_sigma_px = node.get_double("blur_sigma_px", o.blur_sigma_px);
  o.output_obstacle_ids = node.get_bool("output_obstacle_ids", o.output_obstacle_ids);
  o.multithreaded = node.get_bool("multithreaded", o.multithreaded);
  check_render(o, detail::fail_for_node(node));
  return o;
}

}  // namespace mav::world
