# world: the simulated forest (trees on gently rolling ground), fast geometric queries for the
# simulator (collisions, ground truth) and a CPU ray caster that renders the cameras from the
# true pose for the sensors component's simulator backend. Pure library: no DDS.
mav_add_library(mav_world_core
  SOURCES
    src/option_check.cpp
    src/forest_options.cpp
    src/ground.cpp
    src/tree_geometry.cpp
    src/tree_grid.cpp
    src/poisson_disc.cpp
    src/forest.cpp
    src/top_down.cpp
    src/pinhole_camera.cpp
    src/render_options.cpp
    src/noise_table.cpp
    src/mip_texture.cpp
    src/forest_textures.cpp
    src/frame_rays.cpp
    src/tree_raster.cpp
    src/ground_pass.cpp
    src/shade_pass.cpp
    src/lens_blur.cpp
    src/camera_renderer.cpp
    src/render_bench.cpp
  DEPS mav_config mav_files Eigen3::Eigen ${OpenCV_LIBS})
# The renderer's inner loops are written branch-free so GCC vectorises them. Two defaults
# stop it: errno from sqrt (arguments are clamped to >= 0, so it is never set) and the
# assumption that FP operations may trap (nothing here unmasks FP exceptions). Neither flag
# changes a single result: no reassociation, IEEE semantics throughout; contraction into FMA
# is kept off explicitly, so the AVX2 and baseline versions of the hot loops (see
# MAV_WORLD_MULTIVERSION) give bitwise the same images.
target_compile_options(mav_world_core PRIVATE -fno-math-errno -fno-trapping-math -ffp-contract=off)

if(MAV_BUILD_TESTS)
  mav_add_test(world_forest_test SOURCES tests/forest_test.cpp DEPS mav_world_core LABELS unit)
  mav_add_test(world_queries_test SOURCES tests/queries_test.cpp DEPS mav_world_core LABELS unit)
  mav_add_test(world_config_test SOURCES tests/config_test.cpp DEPS mav_world_core LABELS unit)
  mav_add_test(world_render_geometry_test SOURCES tests/render_geometry_test.cpp DEPS mav_world_core LABELS unit)
  mav_add_test(world_render_image_test SOURCES tests/render_image_test.cpp DEPS mav_world_core LABELS unit)
  mav_add_test(world_top_down_test SOURCES tests/top_down_test.cpp DEPS mav_world_core LABELS unit)
endif()
# The render benchmark runs as `mav bench render` (components/tools).
