// Pass 4 of a frame (render_internal.hpp): what each pixel's hit looks like.
//
// Textures are functions of the hit point on the surface (world x, y for the ground; angle
// around the axis and height along it for bark), never of the pixel, so they stay glued to
// the surface as the camera moves, as direct visual odometry needs. Each is one trilinear
// mip-map lookup (forest_textures.hpp) filtered to the pixel's footprint on the surface, so
// distant texture does not alias into flicker from frame to frame.
#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include <opencv2/core.hpp>

#include "fast_math.hpp"
#include "render_internal.hpp"

namespace mav::world::detail {

namespace {

/// Cell of the coarse procedural ground octave laid over the ground tile: it varies the
/// brightness over tens of metres, so the tile's 15 m repetition does not show.
constexpr double kCoarseGroundCellM = 4.0;
constexpr float kCoarseGroundWeight = 0.6f;
/// Standard deviation of one octave of NoiseTable::value (uniform lattice, C1 fade).
constexpr float kValueNoiseSigma = 0.43f;
constexpr int kFogTableSize = 256;
/// Row bands a frame is shaded in when it uses several threads (a few per core, so a core
/// busy with another process does not hold up the frame's last band for long).
constexpr double kShadeStripes = 8.0;

/// The camera's position on a periodic lattice of `cell` metres, split into the lattice
/// index mod `period` and a float fraction, so that a hit point's lattice coordinate is
/// index + fraction + offset / cell with a small offset: exact to float precision anywhere.
struct LatticeOrigin {
  int ix = 0, iy = 0;
  float fx = 0.0f, fy = 0.0f;
  LatticeOrigin(double x, double y, double cell, int period) {
    const double gx = x / cell, gy = y / cell;
    const double flx = std::floor(gx), fly = std::floor(gy);
    ix = static_cast<int>(std::fmod(flx, period) + period) % period;
    iy = static_cast<int>(std::fmod(fly, period) + period) % period;
    fx = static_cast<float>(gx - flx);
    fy = static_cast<float>(gy - fly);
  }
};

}  // namespace

void shade_pass(const ShadeInputs& in, std::uint8_t* out_u8, std::size_t out_stride) {
  const FrameRays& rays = *in.rays;
  const RenderOptions& o = *in.options;
  const NoiseTable& noise = *in.noise;
  const MipTexture& ground_tile = in.textures->ground;
  const MipTexture& bark_tile = in.textures->bark;
  const std::vector<VisibleTree>& visible = *in.visible;
  const bool flat_ground = in.forest->ground().is_flat();
  const Eigen::Vector3d& origin = rays.origin_world_m;

  const float sun[3] = {static_cast<float>(std::cos(o.sun_elevation_rad) * std::cos(o.sun_azimuth_rad)),
                        static_cast<float>(std::cos(o.sun_elevation_rad) * std::sin(o.sun_azimuth_rad)),
                        static_cast<float>(std::sin(o.sun_elevation_rad))};
  const float ambient = static_cast<float>(o.ambient);
  const float diffuse = 1.0f - ambient;
  const float contrast = static_cast<float>(o.texture_contrast);
  const float ground_scale = 255.0f * static_cast<float>(o.ground_albedo);
  const float bark_scale = 255.0f * static_cast<float>(o.bark_albedo);
  const float horizon = static_cast<float>(o.sky_horizon_intensity);
  const float zenith_minus_horizon = static_cast<float>(o.sky_zenith_intensity - o.sky_horizon_intensity);
  const float gain = static_cast<float>(in.exposure_gain);
  const float sigma = static_cast<float>(o.noise_sigma);
  const float pixel_angle = static_cast<float>(1.0 / std::min(rays.fx, rays.fy));
  const float inv_two_pi = 0.5f / std::numbers::pi_v<float>;
  const float flat_light = ambient + diffuse * std::max(0.0f, sun[2]);

  // Fog: visibility exp(-s / F), rescaled to fall to exactly 0 at the visibility range R,
  // (exp(-s / F) - exp(-R / F)) / (1 - exp(-R / F)), so nothing pops in or out there;
  // tabulated over [0, R] and interpolated (the curve is smooth, the table exact to 1e-4).
  const float max_range = static_cast<float>(o.max_range_m);
  std::array<float, kFogTableSize + 2> fog{};
  for (int i = 0; i <= kFogTableSize + 1; ++i) {
    const double s = std::min(1.0, static_cast<double>(i) / kFogTableSize) * o.max_range_m;
    if (o.fog_distance_m > 0.0) {
      const double floor = std::exp(-o.max_range_m / o.fog_distance_m);
      fog[static_cast<std::size_t>(i)] = static_cast<float>((std::exp(-s / o.fog_distance_m) - floor) / (1.0 - floor));
    } else {
      fog[static_cast<std::size_t>(i)] = 1.0f;
    }
  }
  const float fog_index_scale = static_cast<float>(kFogTableSize) / max_range;

  const float inv_ground_texel = 1.0f / ForestTextures::kGroundTexelM;
  const LatticeOrigin tile(origin.x(), origin.y(), ForestTextures::kGroundTexelM, ground_tile.width());
  // The coarse octave's lattice is rotated (so its axes do not line up with the tile's).
  const double coarse_angle = 0.61;
  const float cc = static_cast<float>(std::cos(coarse_angle)), cs = static_cast<float>(std::sin(coarse_angle));
  const LatticeOrigin coarse(cc * origin.x() - cs * origin.y(), cs * origin.x() + cc * origin.y(), kCoarseGroundCellM,
                             NoiseTable::kSize);
  const float inv_coarse_cell = static_cast<float>(1.0 / kCoarseGroundCellM);
  const float coarse_weight = kCoarseGroundWeight / kValueNoiseSigma;
  const float ground_norm = 1.0f / std::sqrt(1.0f + kCoarseGroundWeight * kCoarseGroundWeight);
  const float inv_along_texel = 1.0f / ForestTextures::kBarkAlongTexelM;

  const std::size_t width = static_cast<std::size_t>(rays.width);
  // Rows [v_begin, v_end): every pixel's value depends on that pixel alone (its noise is a hash
  // of its index), so the rows can be shaded on several threads and the image is the same.
  const auto shade_rows = [&](int v_begin, int v_end) {
    for (int v = v_begin; v < v_end; ++v) {
      float row[3];
      rays.row_start(v, row);
      const float* depth = in.depth + v * width;
      const std::int32_t* slot = in.slot + v * width;
      std::uint8_t* out = out_u8 + v * out_stride;
      for (int u = 0; u < rays.width; ++u) {
        const float fu = static_cast<float>(u);
        const float dx = row[0] + fu * rays.du[0], dy = row[1] + fu * rays.du[1], dz = row[2] + fu * rays.du[2];
        const float d_norm = std::sqrt(dx * dx + dy * dy + dz * dz);
        const std::int32_t s = slot[u];
        float value;
        if (s == kSlotSky) {
          value = horizon + zenith_minus_horizon * std::max(0.0f, dz / d_norm);
        } else {
          const float t = depth[u];
          const float range = t * d_norm;
          const float px = t * dx, py = t * dy;  // hit point relative to the camera
          float shaded;
          if (s == kSlotGround) {
            float light = flat_light, cos_incidence = std::abs(dz) / d_norm;
            if (!flat_ground) {
              const float* grad = in.ground_gradient + 2 * (v * width + static_cast<std::size_t>(u));
              const float inv_n = 1.0f / std::sqrt(1.0f + grad[0] * grad[0] + grad[1] * grad[1]);
              const float nx = -grad[0] * inv_n, ny = -grad[1] * inv_n, nz = inv_n;
              light = ambient + diffuse * std::max(0.0f, nx * sun[0] + ny * sun[1] + nz * sun[2]);
              cos_incidence = std::abs(nx * dx + ny * dy + nz * dz) / d_norm;
            }
            // Footprint: geometric mean of the pixel's two axes on the surface.
            const float footprint = range * pixel_angle / std::sqrt(std::max(cos_incidence, 0.02f));
            const float tx = static_cast<float>(tile.ix) + (tile.fx + px * inv_ground_texel);
            const float ty = static_cast<float>(tile.iy) + (tile.fy + py * inv_ground_texel);
            const float fine = ground_tile.sample(tx, ty, footprint * inv_ground_texel);
            // + 1024 cells (a multiple of the 256-cell period): positive, as value() wants.
            const float cx = 1024.0f + coarse.fx + (cc * px - cs * py) * inv_coarse_cell;
            const float cy = 1024.0f + coarse.fy + (cs * px + cc * py) * inv_coarse_cell;
            const float tex = (fine + coarse_weight * noise.value(coarse.ix, cx, coarse.iy, cy)) * ground_norm;
            shaded = ground_scale * std::max(0.05f, 1.0f + contrast * tex) * light;
          } else {
            const VisibleTree& tree = visible[static_cast<std::size_t>(s)];
            const float qx = tree.w[0] + px, qy = tree.w[1] + py, qz = tree.w[2] + t * dz;
            const float h = qx * tree.a[0] + qy * tree.a[1] + qz * tree.a[2];
            const float rx = qx - h * tree.a[0], ry = qy - h * tree.a[1], rz = qz - h * tree.a[2];
            const float rho = std::sqrt(rx * rx + ry * ry + rz * rz);
            float nx = tree.a[0], ny = tree.a[1], nz = tree.a[2];  // the flat top
            if (rho > 0.98f * tree.radius) {
              nx = rx / rho;
              ny = ry / rho;
              nz = rz / rho;
            }
            const float angle = fast_atan2(rx * tree.e2[0] + ry * tree.e2[1] + rz * tree.e2[2],
                                           rx * tree.e1[0] + ry * tree.e1[1] + rz * tree.e1[2]);
            const float around = (angle * inv_two_pi + 0.5f) * static_cast<float>(ForestTextures::kBarkAround);
            const float cos_incidence = std::abs(nx * dx + ny * dy + nz * dz) / d_norm;
            const float footprint = range * pixel_angle / std::sqrt(std::max(cos_incidence, 0.05f));
            const float texels = footprint * std::max(tree.inv_around_texel_m, inv_along_texel);
            const float tex =
                bark_tile.sample(around + tree.around_offset, h * inv_along_texel + tree.along_offset, texels);
            const float light = ambient + diffuse * std::max(0.0f, nx * sun[0] + ny * sun[1] + nz * sun[2]);
            shaded = bark_scale * tree.albedo_scale * std::max(0.05f, 1.0f + contrast * tex) * light;
          }
          const float f = std::min(range * fog_index_scale, static_cast<float>(kFogTableSize));
          const int i = static_cast<int>(f);
          const float visibility = fog[static_cast<std::size_t>(i)] +
                                   (f - static_cast<float>(i)) * (fog[static_cast<std::size_t>(i) + 1] - fog[static_cast<std::size_t>(i)]);
          value = horizon + (shaded - horizon) * visibility;
        }
        value *= gain;
        if (sigma > 0.0f) {
          const unsigned index = static_cast<unsigned>(v * width + static_cast<std::size_t>(u));
          value += sigma * noise.gaussian(hash32(index * 0x9E3779B1u ^ in.noise_frame_key) >> 20);
        }
        out[u] = static_cast<std::uint8_t>(std::clamp(value, 0.0f, 255.0f) + 0.5f);
      }
    }
  };
  if (!o.multithreaded) {
    shade_rows(0, rays.height);
    return;
  }
  // Shading is two thirds of a frame's work, and the camera's frame latency is the first link
  // of the perception chain (camera -> VO -> map -> plan -> command): it uses the free core.
  cv::parallel_for_(
      cv::Range(0, rays.height), [&](const cv::Range& r) { shade_rows(r.start, r.end); }, kShadeStripes);
}

}  // namespace mav::world::detail
