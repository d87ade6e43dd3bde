#pragma once
// How the camera renderer draws the forest: light, atmosphere, sensor effects, culling.
#include <cstdint>

#include "mav_config/config.hpp"

namespace mav::world {

/// Intensities are on the 8-bit scale (0..255) before exposure gain and noise.
struct RenderOptions {
  /// Direction the sunlight comes from: azimuth from world +x towards +y, elevation above
  /// the horizon. Lambertian shading: ambient + (1 - ambient) max(0, n . sun).
  double sun_azimuth_rad = 0.7;
  double sun_elevation_rad = 0.6;
  double ambient = 0.45;
  /// Mean albedo of bark and ground (0..1 of full scale) and the texture contrast, i.e. the
  /// albedo's relative standard deviation before shading.
  double bark_albedo = 0.38;
  double ground_albedo = 0.55;
  double texture_contrast = 0.35;
  /// Sky brightness at the horizon and at the zenith (linear in the ray's elevation sine).
  double sky_horizon_intensity = 215.0;
  double sky_zenith_intensity = 170.0;
  /// Distance fog: a surface at range s keeps about exp(-s / fog_distance_m) of its contrast
  /// against the horizon colour (rescaled to reach exactly 0 at max_range_m); 0 = no fog.
  double fog_distance_m = 40.0;
  /// Visibility range: nothing farther than this along the ray is drawn; such pixels show
  /// the horizon colour and have depth +inf, like sky. With fog the cut is invisible (the fog
  /// is opaque there); it bounds the work per frame. The default keeps exp(-3) = 5 % of the
  /// contrast at 0.9 x the range.
  double max_range_m = 120.0;
  /// Nothing closer than this to the optical centre is drawn (along the optical axis).
  double near_m = 0.05;
  /// Multiplies every intensity (exposure); FrameParams::exposure_gain multiplies this again.
  double exposure_gain = 1.0;
  /// Standard deviation of additive Gaussian pixel noise, intensity levels; 0 = none.
  double noise_sigma = 0.0;
  /// Seed of the pixel noise, mixed with FrameParams::noise_seed.
  std::uint64_t noise_seed = 1;
  /// Gaussian blur of the final image standing in for the lens (softens the aliased trunk
  /// outlines that would otherwise jump by a pixel between frames); 0 = none. The depth
  /// image is never blurred.
  double blur_sigma_px = 0.6;
  /// Also fill RenderedFrame::obstacle_id.
  bool output_obstacle_ids = false;
  /// Shade the rows on OpenCV's thread pool (every core); false = on the calling thread only
  /// (one-core benchmarks). The image is the same either way, bit for bit.
  bool multithreaded = true;

  void validate() const;
  /// Keys of the fields above; unknown keys and out-of-range values are refused.
  static RenderOptions from_config(const config::Node& node);
};

}  // namespace mav::world
