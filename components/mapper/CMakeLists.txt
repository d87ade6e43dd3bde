# mapper: the three OctoMaps of seed Sec. IV-C (mean, near and far depth hypotheses) as a pure
# library: depth maps in, occupied voxels for the planner and binary trees for viewers out.
# mav_mapper_core is what the node runs (Eigen + OpenCV core + OctoMap + mav_config only).
# mav_mapper_sim collects realistic inputs from the rendered VO flight and times the maps on them
# (the benchmark behind `mav bench mapper`; offline tools and tests only, never in the node).
mav_add_library(mav_mapper_core
  SOURCES
    src/hypothesis.cpp
    src/mapper_options.cpp
    src/depth_frame.cpp
    src/true_depth.cpp
    src/scratch_grid.cpp
    src/octree_ops.cpp
    src/multi_hypothesis_map.cpp
  DEPS mav_config mav_files Eigen3::Eigen opencv_core octomap)

mav_add_library(mav_mapper_sim
  SOURCES src/sim/mapper_bench.cpp
  DEPS mav_mapper_core mav_direct_vo_sim)

# The node: build/bin/mav_mapper.
mav_add_component(mapper SOURCES node/mapper_node.cpp node/mapper_node_options.cpp
                  DEPS mav_mapper_core mav_geometry_core mav_msgconv)
target_include_directories(mav_mapper PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/node)

if(MAV_BUILD_TESTS)
  mav_add_test(mapper_map_test SOURCES tests/map_test.cpp tests/test_frames.cpp
               DEPS mav_mapper_core LABELS unit TIMEOUT 60)
  mav_add_test(mapper_io_test SOURCES tests/io_test.cpp tests/true_depth_test.cpp tests/test_frames.cpp
               DEPS mav_mapper_core LABELS unit TIMEOUT 60)
endif()
