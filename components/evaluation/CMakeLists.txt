# evaluation: the metrics and pictures of the offline evaluations (mav eval vo/imu/wind/...):
# depth error per ground-truth depth bin (seed Fig. 7), trajectory error after alignment,
# percentiles, the flight pipeline's per-stage latencies, bar charts and line plots as PNG, PLY point clouds. Pure: Eigen + OpenCV.
mav_add_library(mav_evaluation_core
  SOURCES
    src/depth_error.cpp
    src/trajectory_error.cpp
    src/percentiles.cpp
    src/charts.cpp
    src/ply_writer.cpp
    src/pipeline_latency.cpp
    src/fault_plan.cpp
    src/fault_outcome.cpp
  DEPS mav_config mav_files Eigen3::Eigen opencv_core opencv_imgproc opencv_imgcodecs)

if(MAV_BUILD_TESTS)
  mav_add_test(evaluation_test
    SOURCES tests/depth_error_test.cpp tests/trajectory_error_test.cpp tests/charts_test.cpp
      tests/pipeline_latency_test.cpp tests/fault_test.cpp
    DEPS mav_evaluation_core LABELS unit)
endif()
