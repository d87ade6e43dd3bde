# sensors: camera and IMU sources. mav_sensors_core is the DDS-free part: the EuRoC MAV dataset
# reader, the paced player, a synthetic EuRoC sequence writer for tests, the simulated sensor
# models (IMU, laser altimeter, cameras rendered from the simulator's truth), analytic path specs,
# the TUM RGB-D reader and the EuRoC/TUM dataset export of simulated flights.
mav_add_library(mav_sensors_core
  SOURCES
    src/dataset_error.cpp
    src/euroc_csv.cpp
    src/euroc_calibration.cpp
    src/euroc_dataset.cpp
    src/euroc_player.cpp
    src/synthetic_trajectory.cpp
    src/synthetic_scene.cpp
    src/euroc_synthetic.cpp
    src/sim_imu.cpp
    src/sim_range.cpp
    src/sim_sensor_suite.cpp
    src/live_camera.cpp
    src/path_spec.cpp
    src/path_state.cpp
    src/depth_colormap.cpp
    src/depth_png.cpp
    src/depth_u16.cpp
    src/tum_text.cpp
    src/tum_dataset.cpp
    src/export_files.cpp
    src/export_euroc_writer.cpp
    src/export_tum_writer.cpp
    src/dataset_export.cpp
  DEPS mav_config mav_common mav_files mav_world_core ${OpenCV_LIBS} Eigen3::Eigen)

# The node: build/bin/mav_sensors.
mav_add_component(sensors
  SOURCES node/sensors_node.cpp node/sensors_options.cpp node/euroc_backend.cpp node/sim_backend.cpp
          node/camera_backend.cpp
          node/ros_conversions.cpp
  DEPS mav_sensors_core)
target_include_directories(mav_sensors PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/node)

if(MAV_BUILD_TESTS)
  mav_add_test(sensors_dataset_test SOURCES tests/euroc_dataset_test.cpp DEPS mav_sensors_core LABELS unit)
  mav_add_test(sensors_errors_test SOURCES tests/euroc_errors_test.cpp DEPS mav_sensors_core LABELS unit)
  mav_add_test(sensors_player_test SOURCES tests/euroc_player_test.cpp DEPS mav_sensors_core LABELS unit)
  mav_add_test(sensors_synthetic_test SOURCES tests/euroc_synthetic_test.cpp DEPS mav_sensors_core LABELS unit)
  mav_add_test(sensors_live_camera_test SOURCES tests/live_camera_test.cpp DEPS mav_sensors_core LABELS unit)
  mav_add_test(sensors_sim_models_test SOURCES tests/sim_sensors_test.cpp DEPS mav_sensors_core LABELS unit)
  mav_add_test(sensors_path_spec_test SOURCES tests/path_spec_test.cpp DEPS mav_sensors_core LABELS unit)
  mav_add_test(sensors_export_test SOURCES tests/dataset_export_test.cpp DEPS mav_sensors_core LABELS unit)
  mav_add_test(sensors_tum_test SOURCES tests/tum_dataset_test.cpp DEPS mav_sensors_core LABELS unit)
endif()
