# planner: the seed's receding-horizon planner (Sec. V-A) with multi-hypothesis scoring (Sec. IV-C)
# as a pure library: the max-dispersion trajectory library (build, file, plot), the per-hypothesis
# collision grids and the choice of the trajectory least likely to collide. No DDS, no OctoMap:
# the planner receives occupied voxel centres per hypothesis.
mav_add_library(mav_planner_core
  SOURCES
    src/library.cpp
    src/library_io.cpp
    src/library_plot.cpp
    src/collision_grid.cpp
    src/planner.cpp
    src/takeoff_ramp.cpp
    src/synthetic_forest.cpp
    src/planner_bench.cpp
  DEPS mav_config mav_files Eigen3::Eigen opencv_core opencv_imgproc opencv_imgcodecs)

# The node: build/bin/mav_planner.
mav_add_component(planner SOURCES node/planner_node.cpp node/planner_node_options.cpp DEPS mav_planner_core)
target_include_directories(mav_planner PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/node)

if(MAV_BUILD_TESTS)
  mav_add_test(planner_library_test SOURCES tests/library_test.cpp DEPS mav_planner_core LABELS unit TIMEOUT 60)
  mav_add_test(planner_library_io_test SOURCES tests/library_io_test.cpp DEPS mav_planner_core LABELS unit TIMEOUT 60)
  mav_add_test(planner_grid_test SOURCES tests/collision_grid_test.cpp DEPS mav_planner_core LABELS unit TIMEOUT 60)
  mav_add_test(planner_plan_test SOURCES tests/planner_test.cpp tests/takeoff_ramp_test.cpp DEPS mav_planner_core LABELS unit TIMEOUT 60)
endif()

# build/bin/mav_planner_bench: grid build + scoring of the library on synthetic forests.
mav_add_benchmark(mav_planner_bench SOURCES bench/planner_bench.cpp DEPS mav_planner_core)
