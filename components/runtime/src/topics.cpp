#include "mav_runtime/topics.hpp"

#include <stdexcept>

namespace mav::runtime {

const std::vector<StreamInfo>& stream_table() {
  static const std::vector<StreamInfo> table = {
      {Stream::kFrontImage, "camera/front/image_raw", "sensor_msgs::msg::dds_::Image_", "sensor", true},
      {Stream::kFrontCompressed, "camera/front/image_raw/compressed", "sensor_msgs::msg::dds_::CompressedImage_",
       "video", true},
      {Stream::kFrontCameraInfo, "camera/front/camera_info", "sensor_msgs::msg::dds_::CameraInfo_", "latched", true},
      {Stream::kDownImage, "camera/down/image_raw", "sensor_msgs::msg::dds_::Image_", "sensor", true},
      {Stream::kDownCameraInfo, "camera/down/camera_info", "sensor_msgs::msg::dds_::CameraInfo_", "latched", true},
      {Stream::kImu, "imu", "sensor_msgs::msg::dds_::Imu_", "sensor", true},
      {Stream::kRange, "range", "sensor_msgs::msg::dds_::Range_", "sensor", true},
      {Stream::kState, "state", "mav::msg::dds_::VehicleState_", "state", true},
      {Stream::kOdometry, "odom", "nav_msgs::msg::dds_::Odometry_", "state", true},
      {Stream::kGroundTruth, "sim/ground_truth", "mav::msg::dds_::GroundTruth_", "truth", true},
      {Stream::kCollision, "sim/collisions", "mav::msg::dds_::CollisionEvent_", "event", true},
      {Stream::kIntervention, "sim/interventions", "mav::msg::dds_::InterventionEvent_", "event", true},
      {Stream::kStepAck, "sim/step_done", "mav::msg::dds_::StepAck_", "state", true},
      {Stream::kTrueDepth, "sim/depth", "sensor_msgs::msg::dds_::Image_", "bulk", true},
      {Stream::kVoPose, "vo/pose", "mav::msg::dds_::VoPose_", "state", true},
      {Stream::kVoPoseStamped, "vo/pose_stamped", "geometry_msgs::msg::dds_::PoseStamped_", "state", true},
      {Stream::kDepthMap, "vo/depth", "mav::msg::dds_::DepthMap_", "bulk", true},
      {Stream::kOccupancyMap, "map/octomap", "mav::msg::dds_::OccupancyMap_", "bulk", true},
      {Stream::kObstacleMap, "map/obstacles", "mav::msg::dds_::ObstacleMap_", "bulk", true},
      {Stream::kTrajectory, "plan/trajectory", "mav::msg::dds_::Trajectory_", "command", true},
      {Stream::kPlannedPath, "plan/path", "nav_msgs::msg::dds_::Path_", "state", true},
      {Stream::kAttitudeCommand, "control/attitude", "mav::msg::dds_::AttitudeCommand_", "command", true},
      {Stream::kWindEstimate, "control/wind", "mav::msg::dds_::WindEstimate_", "state", true},
      {Stream::kHeartbeat, "status", "mav::msg::dds_::Heartbeat_", "status", true},
      {Stream::kClock, "clock", "rosgraph_msgs::msg::dds_::Clock_", "state", false},
  };
  return table;
}

const StreamInfo& stream_info(Stream stream) {
  for (const auto& info : stream_table()) {
    if (info.stream == stream) return info;
  }
  throw std::logic_error("stream missing from the stream table");
}

bool is_valid_vehicle_id(std::string_view vehicle_id) {
  if (vehicle_id.empty() || (vehicle_id[0] >= '0' && vehicle_id[0] <= '9')) return false;
  for (char c : vehicle_id) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
    if (!ok) return false;
  }
  return true;
}

std::string topic_name(std::string_view vehicle_id, Stream stream) {
  const StreamInfo& info = stream_info(stream);
  if (!info.vehicle_namespaced) return "rt/" + std::string(info.suffix);
  return "rt/" + std::string(vehicle_id) + "/" + std::string(info.suffix);
}

std::string ros_topic_name(std::string_view dds_topic) {
  if (dds_topic.substr(0, 3) == "rt/") return "/" + std::string(dds_topic.substr(3));
  return std::string(dds_topic);
}

}  // namespace mav::runtime
