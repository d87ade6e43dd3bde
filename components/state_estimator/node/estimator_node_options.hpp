#pragma once
// The state estimator node's options (config/state_estimator/*.yaml): the estimator's own options
// (key `estimator:`; its camera intrinsics are replaced by the down camera's CameraInfo, its
// mount T_body_cam stays from config: CameraInfo has no extrinsics), and how the node publishes.
#include <cstddef>
#include <string>

#include "mav_config/config.hpp"
#include "mav_state_estimator/estimator_options.hpp"

namespace mav::state_estimator {

struct EstimatorNodeOptions {
  StateEstimatorOptions estimator;
  /// IMU-propagated states are published at most this often (>= 100 Hz for the controller; the
  /// camera-rate updates are always published), Hz.
  double imu_publish_rate_hz = 200.0;
  /// Also publish nav_msgs/Odometry (rt/<vehicle>/odom) for ROS 2 tools.
  bool publish_odometry = true;
  /// Inputs wait in a time-ordered queue until the IMU has passed their stamp (the estimator
  /// needs one time order over three topics); at most this many wait, the oldest is dropped.
  std::size_t reorder_capacity = 32;

  /// Where the estimate is checkpointed for a restart (state_checkpoint.hpp): "auto" is
  /// <temp dir>/mav_state_estimator_<vehicle>_domain<N>.checkpoint, "" none (a restart begins a
  /// new frame at the origin).
  std::string checkpoint_file = "auto";
  /// A checkpoint is written this often, s of the estimate's time.
  double checkpoint_period_s = 0.1;
  /// A checkpoint is used only when the inputs the restarted estimator gets reach its stamp and
  /// are at most this much newer (else it is another flight's, or too old to bridge), s.
  double checkpoint_max_age_s = 10.0;
  /// At start the inputs are gathered this long (wall s) from the first one, then fed in one
  /// time order: the sensors' transient-local history arrives as three bursts in any order.
  double catch_up_wait_s = 0.3;
  /// With a checkpoint, until the history of every stream reaches back to it, at most this long.
  double checkpoint_max_wait_s = 1.5;

  /// Keys estimator, imu_publish_rate_hz, publish_odometry, reorder_capacity, checkpoint_file,
  /// checkpoint_period_s, checkpoint_max_age_s, catch_up_wait_s, checkpoint_max_wait_s; unknown refused.
  static EstimatorNodeOptions from_config(const config::Node& node);
};

}  // namespace mav::state_estimator
