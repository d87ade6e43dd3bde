// Options from YAML: every field readable, unknown keys and bad values refused with the file,
// the key path and the allowed range in the message; validate() names the struct instead.
#include <gtest/gtest.h>

#include "mav_world/forest_options.hpp"
#include "mav_world/pinhole_camera.hpp"
#include "mav_world/render_bench.hpp"
#include "mav_world/render_options.hpp"
#include "world_test_util.hpp"

namespace {

using mav::config::Node;
using mav::world::ForestOptions;
using mav::world::PinholeCamera;
using mav::world::RenderOptions;
using mav::world::testing::error_of;

ForestOptions forest_from(const std::string& yaml) {
  return ForestOptions::from_config(Node::from_string(yaml, "world.yaml").child("forest"));
}

TEST(ForestConfig, ReadsEveryKey) {
  const ForestOptions o = forest_from(
      "forest:\n  seed: 42\n  preset: low\n  x_min_m: -10\n  x_max_m: 90\n  y_min_m: -30\n  y_max_m: 30\n"
      "  radius_min_m: 0.15\n  radius_max_m: 0.4\n  height_min_m: 5\n  height_max_m: 12\n  lean_max_rad: 0.1\n"
      "  lean_fraction: 0.2\n  min_spacing_fraction: 0.4\n  ground_amplitude_m: 0.5\n  ground_wavelength_m: 40\n"
      "  start_x_m: 1\n  start_y_m: 2\n  clear_radius_m: 5\n  grid_cell_m: 4\n");
  EXPECT_EQ(o.seed, 42u);
  EXPECT_EQ(o.preset, "low");
  EXPECT_DOUBLE_EQ(o.effective_density_trees_per_m2(), 1.0 / 144.0);
  EXPECT_DOUBLE_EQ(o.x_min_m, -10);
  EXPECT_DOUBLE_EQ(o.y_max_m, 30);
  EXPECT_DOUBLE_EQ(o.radius_max_m, 0.4);
  EXPECT_DOUBLE_EQ(o.height_min_m, 5);
  EXPECT_DOUBLE_EQ(o.lean_fraction, 0.2);
  EXPECT_DOUBLE_EQ(o.min_spacing_m(), 0.4 * 12.0);
  EXPECT_DOUBLE_EQ(o.ground_wavelength_m, 40);
  EXPECT_DOUBLE_EQ(o.start_y_m, 2);
  EXPECT_DOUBLE_EQ(o.effective_grid_cell_m(), 4);
  // Absent section: the defaults (the paper's dense forest).
  const ForestOptions d = ForestOptions::from_config(Node::from_string("other: 1\n", "w.yaml").child("forest", false));
  EXPECT_EQ(d.preset, "high");
  EXPECT_DOUBLE_EQ(d.effective_density_trees_per_m2(), 1.0 / 36.0);
}

TEST(ForestConfig, DensityAloneMeansCustom) {
  const ForestOptions o = forest_from("forest:\n  density_trees_per_m2: 0.05\n");
  EXPECT_EQ(o.preset, "custom");
  EXPECT_DOUBLE_EQ(o.effective_density_trees_per_m2(), 0.05);
}

TEST(ForestConfig, ErrorsNameTheFileTheKeyAndTheRange) {
  EXPECT_EQ(error_of([] { forest_from("forest:\n  density_trees_per_m2: 0\n"); }),
            "world.yaml: key 'forest.density_trees_per_m2': expected a number in (0, 1] trees per m^2 (preset "
            "custom), got 0");
  EXPECT_EQ(error_of([] { forest_from("forest:\n  radius_min_m: 0.3\n  radius_max_m: 0.2\n"); }),
            "world.yaml: key 'forest.radius_max_m': expected a number in [radius_min_m, 5], got 0.2");
  EXPECT_EQ(error_of([] { forest_from("forest:\n  height_min_m: 9\n  height_max_m: 8\n"); }),
            "world.yaml: key 'forest.height_max_m': expected a number in [height_min_m, 100], got 8");
  EXPECT_EQ(error_of([] { forest_from("forest:\n  x_min_m: 10\n  x_max_m: 5\n"); }),
            "world.yaml: key 'forest.x_max_m': expected a number in (x_min_m, x_min_m + 20000], got 5");
  EXPECT_NE(error_of([] { forest_from("forest:\n  densty_trees_per_m2: 0.1\n"); }).find("densty_trees_per_m2"),
            std::string::npos);
  EXPECT_NE(error_of([] { forest_from("forest:\n  preset: medium\n"); }).find("key 'forest.preset'"),
            std::string::npos);
  EXPECT_NE(error_of([] { forest_from("forest:\n  preset: high\n  density_trees_per_m2: 0.1\n"); })
                .find("key 'forest.density_trees_per_m2': expected to be left out unless preset is custom"),
            std::string::npos);
  // Trunks that could overlap at the minimum spacing.
  EXPECT_NE(error_of([] { forest_from("forest:\n  min_spacing_fraction: 0.1\n"); })
                .find("key 'forest.min_spacing_fraction': expected at least 2 radius_max_m sqrt(density)"),
            std::string::npos);
  EXPECT_NE(error_of([] { forest_from("forest:\n  ground_amplitude_m: 3\n  ground_wavelength_m: 10\n"); })
                .find("key 'forest.ground_amplitude_m': expected gently rolling ground"),
            std::string::npos);
  EXPECT_NE(error_of([] { forest_from("forest:\n  lean_max_rad: 0.9\n"); })
                .find("key 'forest.lean_max_rad': expected a number in [0, 0.5], got 0.9"),
            std::string::npos);
}

TEST(ForestConfig, ValidateNamesTheStruct) {
  ForestOptions o;
  o.radius_min_m = -1.0;
  EXPECT_EQ(error_of([&] { o.validate(); }),
            "world::ForestOptions: key 'radius_min_m': expected a number in (0, 5], got -1");
  ForestOptions ok;
  EXPECT_EQ(error_of([&] { ok.validate(); }), "");
}

TEST(RenderConfig, ReadsAndRejects) {
  const RenderOptions o = RenderOptions::from_config(
      Node::from_string("render: {fog_distance_m: 0, noise_sigma: 3, exposure_gain: 1.5, output_obstacle_ids: true, multithreaded: false}\n",
                        "r.yaml")
          .child("render"));
  EXPECT_DOUBLE_EQ(o.fog_distance_m, 0.0);
  EXPECT_DOUBLE_EQ(o.noise_sigma, 3.0);
  EXPECT_DOUBLE_EQ(o.exposure_gain, 1.5);
  EXPECT_TRUE(o.output_obstacle_ids);
  EXPECT_FALSE(o.multithreaded);
  EXPECT_EQ(error_of([] {
              RenderOptions::from_config(Node::from_string("render: {exposure_gain: 0}\n", "r.yaml").child("render"));
            }),
            "r.yaml: key 'render.exposure_gain': expected a number in (0, 16], got 0");
  EXPECT_NE(error_of([] {
              RenderOptions::from_config(Node::from_string("render: {fogg: 1}\n", "r.yaml").child("render"));
            }).find("fogg"),
            std::string::npos);
}

TEST(CameraConfig, CentreFollowsTheSizeAndIsChecked) {
  const PinholeCamera c = PinholeCamera::from_config(
      Node::from_string("camera: {width_px: 160, height_px: 120, fx_px: 100, fy_px: 100}\n", "c.yaml").child("camera"));
  EXPECT_DOUBLE_EQ(c.cx_px, 79.5);
  EXPECT_DOUBLE_EQ(c.cy_px, 59.5);
  EXPECT_EQ(error_of([] {
              PinholeCamera::from_config(
                  Node::from_string("camera: {width_px: 160, cx_px: 200}\n", "c.yaml").child("camera"));
            }),
            "c.yaml: key 'camera.cx_px': expected a number in [-0.5, width_px - 0.5], got 200");
  PinholeCamera bad;
  bad.fx_px = 0.0;
  EXPECT_EQ(error_of([&] { bad.validate(); }), "world::PinholeCamera: key 'fx_px': expected a number in (0, 1e5], got 0");
}

TEST(BenchConfig, ValidateRefusesNonsense) {
  mav::world::RenderBenchOptions o;
  o.frames = 0;
  EXPECT_NE(error_of([&] { o.validate(); }).find("key 'frames'"), std::string::npos);
}

}  // namespace
