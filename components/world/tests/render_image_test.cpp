// The rendered image: deterministic, textured where direct visual odometry needs gradients,
// consistent from frame to frame under known motion, and honouring exposure and noise.
#include <cmath>
#include <cstring>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "mav_world/camera_renderer.hpp"
#include "mav_world/render_bench.hpp"
#include "world_test_util.hpp"

namespace {

using mav::world::CameraRenderer;
using mav::world::Forest;
using mav::world::ForestOptions;
using mav::world::FrameParams;
using mav::world::PinholeCamera;
using mav::world::RenderedFrame;
using mav::world::RenderOptions;
using mav::world::T_world_cam_down;
using mav::world::T_world_cam_forward;

ForestOptions forest_options(std::uint64_t seed) {
  ForestOptions o;
  o.seed = seed;
  o.x_min_m = -20;
  o.x_max_m = 160;
  o.y_min_m = -70;
  o.y_max_m = 70;
  return o;
}

RenderOptions with_ids() {
  RenderOptions o;
  o.output_obstacle_ids = true;
  return o;
}

bool identical(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && a.isContinuous() && b.isContinuous() &&
         std::memcmp(a.data, b.data, a.total() * a.elemSize()) == 0;
}

const Eigen::Isometry3d kFront = T_world_cam_forward({0.0, 0.0, 1.5}, 0.1, 0.05);

TEST(RenderImage, SameSeedSameBitsDifferentSeedDifferentImage) {
  const Forest a = mav::world::generate_forest(forest_options(1));
  const Forest b = mav::world::generate_forest(forest_options(1));
  const Forest c = mav::world::generate_forest(forest_options(2));
  RenderOptions noisy = with_ids();
  noisy.noise_sigma = 3.0;
  CameraRenderer ra(a, PinholeCamera::front_640x480(), noisy), rb(b, PinholeCamera::front_640x480(), noisy),
      rc(c, PinholeCamera::front_640x480(), noisy);
  const RenderedFrame fa = ra.render(kFront, {1.0, 7});
  const RenderedFrame fb = rb.render(kFront, {1.0, 7});
  EXPECT_TRUE(identical(fa.image_u8, fb.image_u8));
  EXPECT_TRUE(identical(fa.depth_m, fb.depth_m));
  EXPECT_TRUE(identical(fa.obstacle_id, fb.obstacle_id));
  // The same renderer again, after rendering something else in between.
  ra.render(T_world_cam_forward({30.0, 5.0, 2.0}, 1.0));
  EXPECT_TRUE(identical(ra.render(kFront, {1.0, 7}).image_u8, fa.image_u8));
  const RenderedFrame fc = rc.render(kFront, {1.0, 7});
  cv::Mat diff;
  cv::absdiff(fa.image_u8, fc.image_u8, diff);
  EXPECT_GT(cv::mean(diff)[0], 5.0);
}

/// Mean |dI/du| + |dI/dv| (central differences) over pixels of `id` nearer than max_depth_m
/// whose 3 x 3 neighbourhood all sees the same obstacle (no silhouettes).
double mean_gradient(const RenderedFrame& f, bool trees, double max_depth_m) {
  double sum = 0.0;
  int n = 0;
  for (int v = 1; v + 1 < f.image_u8.rows; ++v) {
    for (int u = 1; u + 1 < f.image_u8.cols; ++u) {
      const std::int32_t id = f.obstacle_id.at<std::int32_t>(v, u);
      if ((trees && id < 0) || (!trees && id != mav::world::kPixelGround)) continue;
      if (f.depth_m.at<float>(v, u) > max_depth_m) continue;
      bool uniform = true;
      for (int dv = -1; dv <= 1; ++dv) {
        for (int du = -1; du <= 1; ++du) uniform = uniform && f.obstacle_id.at<std::int32_t>(v + dv, u + du) == id;
      }
      if (!uniform) continue;
      const double gu = 0.5 * (f.image_u8.at<std::uint8_t>(v, u + 1) - f.image_u8.at<std::uint8_t>(v, u - 1));
      const double gv = 0.5 * (f.image_u8.at<std::uint8_t>(v + 1, u) - f.image_u8.at<std::uint8_t>(v - 1, u));
      sum += std::abs(gu) + std::abs(gv);
      ++n;
    }
  }
  EXPECT_GT(n, 2000) << (trees ? "trunk" : "ground") << " pixels";
  return n > 0 ? sum / n : 0.0;
}

TEST(RenderImage, ShadingOnThePoolGivesTheSameBitsAsOneThread) {
  const Forest forest = mav::world::generate_forest(forest_options(3));
  RenderOptions pooled = with_ids();
  pooled.noise_sigma = 2.0;
  RenderOptions serial = pooled;
  serial.multithreaded = false;
  ASSERT_TRUE(pooled.multithreaded);  // the default: the sensors component shades on every core
  CameraRenderer rp(forest, PinholeCamera::front_640x480(), pooled), rs(forest, PinholeCamera::front_640x480(), serial);
  for (int k = 0; k < 3; ++k) {
    const Eigen::Isometry3d T = T_world_cam_forward({1.5 * k, 0.3 * k, 1.5}, 0.1 * k, 0.05);
    const RenderedFrame fp = rp.render(T, {1.0, static_cast<std::uint64_t>(k)});
    const RenderedFrame fs = rs.render(T, {1.0, static_cast<std::uint64_t>(k)});
    EXPECT_TRUE(identical(fp.image_u8, fs.image_u8)) << "frame " << k;
    EXPECT_TRUE(identical(fp.depth_m, fs.depth_m)) << "frame " << k;
  }
}

TEST(RenderImage, TrunksAndGroundCarryTexture) {
  const Forest forest = mav::world::generate_forest(forest_options(3));
  CameraRenderer textured(forest, PinholeCamera::front_640x480(), with_ids());
  RenderOptions flat = with_ids();
  flat.texture_contrast = 0.0;
  CameraRenderer untextured(forest, PinholeCamera::front_640x480(), flat);
  const RenderedFrame t = textured.render(kFront);
  const RenderedFrame u = untextured.render(kFront);
  const double trunk = mean_gradient(t, true, 12.0), trunk_flat = mean_gradient(u, true, 12.0);
  const double ground = mean_gradient(t, false, 8.0), ground_flat = mean_gradient(u, false, 8.0);
  EXPECT_GT(trunk, 1.5);
  EXPECT_GT(ground, 1.5);
  EXPECT_GT(trunk, 3.0 * trunk_flat);  // the gradients come from the texture, not the shading
  EXPECT_GT(ground, 3.0 * ground_flat);
}

TEST(RenderImage, DownwardCameraSeesTexturedGround) {
  const Forest forest = mav::world::generate_forest(forest_options(3));
  CameraRenderer down(forest, PinholeCamera::down_160x120(), with_ids());
  const RenderedFrame f = down.render(T_world_cam_down({20.0, 0.5, 1.5}, 0.3));
  EXPECT_EQ(f.image_u8.size(), cv::Size(160, 120));
  int finite = 0;
  for (int v = 0; v < 120; ++v) {
    for (int u = 0; u < 160; ++u) finite += std::isfinite(f.depth_m.at<float>(v, u)) ? 1 : 0;
  }
  EXPECT_EQ(finite, 160 * 120);
  cv::Mat gx, gy;
  cv::Sobel(f.image_u8, gx, CV_32F, 1, 0);
  cv::Sobel(f.image_u8, gy, CV_32F, 0, 1);
  EXPECT_GT(cv::mean(cv::abs(gx))[0] + cv::mean(cv::abs(gy))[0], 8.0);  // Sobel is 8x a unit difference
}

/// Warps frame 2 into frame 1 with the true depth and motion: for each pixel of frame 2 with
/// a surface behind it, project its 3-D point into frame 1 and compare intensities there.
/// Skips pixels next to depth edges (occlusions) and those landing outside frame 1.
double warp_error(const RenderedFrame& f1, const Eigen::Isometry3d& T1, const RenderedFrame& f2,
                  const Eigen::Isometry3d& T2, const PinholeCamera& c, int* used) {
  const Eigen::Isometry3d T_1_2 = T1.inverse() * T2;
  cv::Mat image1;
  f1.image_u8.convertTo(image1, CV_32F);
  double sum = 0.0;
  int n = 0;
  for (int v = 2; v < c.height_px - 2; ++v) {
    for (int u = 2; u < c.width_px - 2; ++u) {
      const float z2 = f2.depth_m.at<float>(v, u);
      if (!std::isfinite(z2) || z2 > 30.0f) continue;
      bool smooth = true;
      for (int dv = -2; dv <= 2 && smooth; ++dv) {
        for (int du = -2; du <= 2; ++du) {
          const float zn = f2.depth_m.at<float>(v + dv, u + du);
          if (!(std::abs(zn - z2) < 0.05f * z2)) smooth = false;
        }
      }
      if (!smooth) continue;
      const Eigen::Vector3d p2(z2 * (u - c.cx_px) / c.fx_px, z2 * (v - c.cy_px) / c.fy_px, z2);
      const Eigen::Vector3d p1 = T_1_2 * p2;
      const double u1 = c.fx_px * p1.x() / p1.z() + c.cx_px, v1 = c.fy_px * p1.y() / p1.z() + c.cy_px;
      if (u1 < 2 || v1 < 2 || u1 > c.width_px - 3 || v1 > c.height_px - 3) continue;
      const float z1 = f1.depth_m.at<float>(cvRound(v1), cvRound(u1));
      if (!(std::abs(z1 - p1.z()) < 0.02 * p1.z())) continue;  // occluded in frame 1
      cv::Mat patch;
      cv::getRectSubPix(image1, cv::Size(1, 1), cv::Point2f(static_cast<float>(u1), static_cast<float>(v1)), patch);
      sum += std::abs(patch.at<float>(0, 0) - static_cast<float>(f2.image_u8.at<std::uint8_t>(v, u)));
      ++n;
    }
  }
  *used = n;
  return n > 0 ? sum / n : 1e9;
}

TEST(RenderImage, ConsecutiveFramesAgreeAfterWarpingByTheTrueMotion) {
  const Forest forest = mav::world::generate_forest(forest_options(4));
  const PinholeCamera cam = PinholeCamera::front_640x480();
  CameraRenderer renderer(forest, cam, with_ids());
  // One frame at 15 Hz and 1.5 m/s: 10 cm forward, a little sideways, up and yawed.
  const Eigen::Isometry3d T1 = T_world_cam_forward({0.0, 0.0, 1.5}, 0.05, 0.08);
  const Eigen::Isometry3d T2 = T_world_cam_forward({0.1, 0.01, 1.51}, 0.058, 0.085);
  const RenderedFrame f1 = renderer.render(T1);
  const RenderedFrame f2 = renderer.render(T2);
  int used = 0;
  const double warped = warp_error(f1, T1, f2, T2, cam, &used);
  EXPECT_GT(used, 50000);
  // Against the raw difference (no warp), to show the warp is what makes them agree.
  cv::Mat diff;
  cv::absdiff(f1.image_u8, f2.image_u8, diff);
  const double unwarped = cv::mean(diff)[0];
  EXPECT_LT(warped, 2.5) << "unwarped " << unwarped;
  EXPECT_LT(warped, 0.35 * unwarped);
}

TEST(RenderImage, ExposureGainScalesTheImage) {
  const Forest forest = mav::world::generate_forest(forest_options(5));
  RenderOptions o = with_ids();
  o.exposure_gain = 0.8;
  CameraRenderer renderer(forest, PinholeCamera::front_640x480(), o);
  const double full = cv::mean(renderer.render(kFront, {1.0, 0}).image_u8)[0];
  const double half = cv::mean(renderer.render(kFront, {0.5, 0}).image_u8)[0];
  EXPECT_NEAR(half / full, 0.5, 0.01);
  EXPECT_GT(full, 60.0);
}

TEST(RenderImage, PixelNoiseIsGaussianSeededPerFrame) {
  const Forest forest = mav::world::generate_forest(forest_options(5));
  RenderOptions quiet = with_ids(), noisy = with_ids();
  quiet.blur_sigma_px = noisy.blur_sigma_px = 0.0;  // look at the noise itself
  noisy.noise_sigma = 4.0;
  CameraRenderer clean(forest, PinholeCamera::front_640x480(), quiet);
  CameraRenderer renderer(forest, PinholeCamera::front_640x480(), noisy);
  const cv::Mat base = clean.render(kFront).image_u8;
  const cv::Mat a = renderer.render(kFront, {1.0, 1}).image_u8;
  const cv::Mat a_again = renderer.render(kFront, {1.0, 1}).image_u8;
  const cv::Mat b = renderer.render(kFront, {1.0, 2}).image_u8;
  EXPECT_TRUE(identical(a, a_again));
  cv::Mat da, dab;
  cv::subtract(a, base, da, cv::noArray(), CV_32F);
  cv::subtract(a, b, dab, cv::noArray(), CV_32F);
  cv::Scalar mean, sd;
  cv::meanStdDev(da, mean, sd);
  EXPECT_NEAR(mean[0], 0.0, 0.1);
  EXPECT_NEAR(sd[0], 4.0, 0.3);  // 4 plus the rounding to integers
  cv::meanStdDev(dab, mean, sd);
  EXPECT_NEAR(sd[0], 4.0 * std::sqrt(2.0), 0.4);  // independent between frames
}

TEST(RenderImage, LensBlurIsAGaussianOfTheSharpImage) {
  const Forest forest = mav::world::generate_forest(forest_options(6));
  RenderOptions sharp_options = with_ids(), soft_options = with_ids();
  sharp_options.blur_sigma_px = 0.0;
  soft_options.blur_sigma_px = 0.6;
  CameraRenderer sharp(forest, PinholeCamera::front_640x480(), sharp_options);
  CameraRenderer soft(forest, PinholeCamera::front_640x480(), soft_options);
  const RenderedFrame a = sharp.render(kFront);
  const RenderedFrame b = soft.render(kFront);
  cv::Mat expected, diff;
  cv::GaussianBlur(a.image_u8, expected, cv::Size(5, 5), 0.6, 0.6, cv::BORDER_REPLICATE);
  cv::absdiff(expected, b.image_u8, diff);
  double worst = 0.0;
  cv::minMaxLoc(diff, nullptr, &worst);
  EXPECT_LE(worst, 1.0);  // OpenCV rounds its fixed-point kernel differently
  EXPECT_TRUE(identical(a.depth_m, b.depth_m));  // depth is never blurred
}

TEST(RenderBench, ReportsWhatItRendered) {
  mav::world::RenderBenchOptions o;
  o.frames = 5;
  o.warmup_frames = 1;
  o.camera = PinholeCamera::down_160x120();
  o.preset = "low";
  const mav::world::RenderBenchResult r = mav::world::bench_render(o);
  EXPECT_EQ(r.frames, 5u);
  EXPECT_EQ(r.width, 160);
  EXPECT_EQ(r.height, 120);
  EXPECT_GT(r.trees, 100u);
  EXPECT_GT(r.fps, 0.0);
  EXPECT_NEAR(r.fps * r.ms_per_frame, 1000.0, 1e-6);
  EXPECT_LE(r.ms_min_frame, r.ms_per_frame);
  EXPECT_GE(r.ms_max_frame, r.ms_per_frame);
  EXPECT_GT(r.cpu_ms_per_frame, 0.0);
}

}  // namespace
