#pragma once
// The one table of the system's streams: topic name under ROS 2's "rt/" prefix, namespaced by
// vehicle, the DDS type name and the QoS profile (config/qos/profiles.xml) each one uses.
#include <string>
#include <string_view>
#include <vector>

namespace mav::runtime {

enum class Stream {
  kFrontImage,         // sensor_msgs/Image, raw front camera (vehicle-local)
  kFrontCompressed,    // sensor_msgs/CompressedImage, JPEG front camera across the link
  kFrontCameraInfo,    // sensor_msgs/CameraInfo
  kDownImage,          // sensor_msgs/Image, downward camera (vehicle-local)
  kDownCameraInfo,     // sensor_msgs/CameraInfo
  kImu,                // sensor_msgs/Imu
  kRange,              // sensor_msgs/Range, downward laser ranger
  kState,              // mav/VehicleState from the state estimator
  kOdometry,           // nav_msgs/Odometry, the same state for ROS 2 viewers
  kGroundTruth,        // mav/GroundTruth from the simulator
  kCollision,          // mav/CollisionEvent from the simulator
  kIntervention,       // mav/InterventionEvent: the simulator's safety pilot took over
  kStepAck,            // mav/StepAck, lockstep: "finished with step t" (sim only)
  kTrueDepth,          // sensor_msgs/Image 16UC1 (mm, 0 = none), ground-truth depth of each front frame (sim only)
  kVoPose,             // mav/VoPose with tracking status
  kVoPoseStamped,      // geometry_msgs/PoseStamped, the same pose for ROS 2 viewers
  kDepthMap,           // mav/DepthMap, inverse depth and variance
  kOccupancyMap,       // mav/OccupancyMap, keyed by hypothesis
  kObstacleMap,        // mav/ObstacleMap: occupied voxel centres of the local window, for the planner
  kTrajectory,         // mav/Trajectory, planner -> controller
  kPlannedPath,        // nav_msgs/Path, the same trajectory for ROS 2 viewers
  kAttitudeCommand,    // mav/AttitudeCommand, controller -> autopilot / simulator
  kWindEstimate,       // mav/WindEstimate
  kHeartbeat,          // mav/Heartbeat of every component
  kClock,              // rosgraph_msgs/Clock, simulation time (not namespaced)
};

struct StreamInfo {
  Stream stream;
  std::string_view suffix;       // "camera/front/image_raw"; the topic is rt/<vehicle>/<suffix>
  std::string_view type_name;    // DDS type name as registered (ROS 2 mangling)
  std::string_view qos_profile;  // data_writer / data_reader profile name
  bool vehicle_namespaced;       // false for rt/clock
};

/// Every stream, in declaration order.
const std::vector<StreamInfo>& stream_table();
const StreamInfo& stream_info(Stream stream);

/// "rt/<vehicle>/<suffix>" (or "rt/clock"). Vehicle ids are [A-Za-z0-9_]+ (ROS 2 name rules).
std::string topic_name(std::string_view vehicle_id, Stream stream);

/// True when `vehicle_id` is a valid ROS 2 namespace token.
bool is_valid_vehicle_id(std::string_view vehicle_id);

/// Strips the "rt/" prefix: the name ROS 2 tools show ("/mav1/imu").
std::string ros_topic_name(std::string_view dds_topic);

}  // namespace mav::runtime
