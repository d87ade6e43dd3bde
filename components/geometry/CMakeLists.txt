# geometry: SO(3)/SE(3) on Eigen (exp/log, Jacobians, adjoint) and gyro preintegration on SO(3)
# (seed Sec. IV-B, Eq. 3-6), and a pose history looked up by stamp. Pure library, header + small sources, no DDS.
mav_add_library(mav_geometry_core
  SOURCES
    src/so3.cpp
    src/se3.cpp
    src/gyro_preintegration.cpp
    src/pose_history.cpp
  DEPS Eigen3::Eigen)

if(MAV_BUILD_TESTS)
  mav_add_test(geometry_lie_test SOURCES tests/lie_test.cpp DEPS mav_geometry_core LABELS unit TIMEOUT 30)
  mav_add_test(geometry_preintegration_test SOURCES tests/preintegration_test.cpp DEPS mav_geometry_core
               LABELS unit TIMEOUT 30)
  mav_add_test(geometry_pose_history_test SOURCES tests/pose_history_test.cpp DEPS mav_geometry_core
               LABELS unit TIMEOUT 30)
endif()
