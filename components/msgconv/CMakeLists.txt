# msgconv: the consumer side of the IDL types - ROS 2-layout images, camera info, IMU and range
# messages into OpenCV / Eigen values the pure libraries take. Depends on the generated types
# (Fast CDR), never on a DDS participant; used by the nodes.
mav_add_library(mav_msgconv
  SOURCES src/sensor_conversions.cpp src/depth_map_conversions.cpp
  DEPS mav_idl Eigen3::Eigen opencv_core opencv_imgproc opencv_imgcodecs)

if(MAV_BUILD_TESTS)
  mav_add_test(msgconv_test SOURCES tests/sensor_conversions_test.cpp tests/depth_map_conversions_test.cpp DEPS mav_msgconv LABELS unit)
endif()
