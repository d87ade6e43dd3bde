# direct_vo: the seed's perception (Sec. IV) as a pure library: undistortion, image pyramid,
# direct SE(3) tracking against a semi-dense keyframe (Eq. 1) with the gyro rotation prior
# (Eq. 3-6), metric scale from the vehicle's own displacement, keyframe management and the
# semi-dense map (components/semidense). No DDS: a unit test drives it with rendered images.
mav_add_library(mav_direct_vo_core
  SOURCES
    src/camera.cpp
    src/undistorter.cpp
    src/image_pyramid.cpp
    src/tracking_reference.cpp
    src/direct_tracker.cpp
    src/sample_buffers.cpp
    src/scale_estimator.cpp
    src/direct_vo_options.cpp
    src/direct_vo.cpp
  DEPS mav_config mav_geometry_core mav_semidense_core Eigen3::Eigen opencv_core opencv_imgproc opencv_calib3d)

# The offline harness (rendered forest flights, the benchmark behind `mav bench vo`): kept out of
# the core so the core does not depend on the simulator's world and sensor models.
mav_add_library(mav_direct_vo_sim
  SOURCES src/sim/vo_flight.cpp
  DEPS mav_direct_vo_core mav_world_core mav_sensors_core)

# The node: build/bin/mav_direct_vo.
mav_add_component(direct_vo SOURCES node/direct_vo_node.cpp node/vo_node_options.cpp
                  DEPS mav_direct_vo_core mav_msgconv)
target_include_directories(mav_direct_vo PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/node)

if(MAV_BUILD_TESTS)
  mav_add_test(direct_vo_tracker_test SOURCES tests/tracker_test.cpp
               DEPS mav_direct_vo_core mav_world_core LABELS unit TIMEOUT 60)
  mav_add_test(direct_vo_prior_test SOURCES tests/prior_test.cpp
               DEPS mav_direct_vo_core mav_sensors_core LABELS unit TIMEOUT 30)
  mav_add_test(direct_vo_pipeline_test SOURCES tests/pipeline_test.cpp
               DEPS mav_direct_vo_sim LABELS unit TIMEOUT 120)
  # Not a test: prints the issue's figures for one rendered flight (usage in tests/flight_probe.cpp).
  add_executable(direct_vo_flight_probe tests/flight_probe.cpp)
  target_link_libraries(direct_vo_flight_probe PRIVATE mav_direct_vo_sim)
  # Not a test: replays a recording of the node's inputs (usage in tests/replay_probe.cpp).
  add_executable(direct_vo_replay_probe tests/replay_probe.cpp)
  target_link_libraries(direct_vo_replay_probe PRIVATE mav_direct_vo_core opencv_imgcodecs)
endif()
