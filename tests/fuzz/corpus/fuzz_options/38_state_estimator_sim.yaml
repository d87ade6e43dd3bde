&# mav_state_estimator (vehicle host) on the simulated airframe: downward-camera KLT flow + IMU +
# laser altimeter (seed Sec. V-B). The camera intrinsics come from the down camera's camera_info;
# its mount must match the sensors config (config/sensors/sim.yaml, down_camera.T_body_cam: the
# simulator's default, looking down 5 cm below the body origin, image top towards body +x).
imu_publish_rate_hz: 200        # IMU-propagated states for the controller (>= 100 Hz)
publish_odometry: true          # nav_msgs/Odometry on rt/mav1/odom for ROS 2 tools
reorder_capacity: 32            # inputs waiting for the IMU to pass their stamp
estimator: {}                   # StateEstimatorOptions: camera {T_body_cam}, flow, attitude, filter (defaults)
