#pragma once
// Every struct of idl/*.idl as its generated Fast DDS type, for the CDR harnesses and the seed
// generator. fuzz_cdr checks at start-up that this list covers SchemaSet::from_embedded()'s
// structs, so a new IDL type that is not added here fails its ctest run.
#include "builtin_interfacesPubSubTypes.h"
#include "geometry_msgsPubSubTypes.h"
#include "mav_controlPubSubTypes.h"
#include "mav_corePubSubTypes.h"
#include "mav_mappingPubSubTypes.h"
#include "mav_perceptionPubSubTypes.h"
#include "mav_planningPubSubTypes.h"
#include "mav_simPubSubTypes.h"
#include "mav_statePubSubTypes.h"
#include "mav_systemPubSubTypes.h"
#include "nav_msgsPubSubTypes.h"
#include "rosgraph_msgsPubSubTypes.h"
#include "sensor_msgsPubSubTypes.h"
#include "std_msgsPubSubTypes.h"

// X(IDL type): in a fixed order, because a seed's first byte selects the type by its index.
// Append new types at the end so the committed CDR seeds keep their meaning.
#define MAV_FUZZ_IDL_TYPES(X)                                                                                \
  X(builtin_interfaces::msg::Time) X(std_msgs::msg::Header) X(rosgraph_msgs::msg::Clock)                     \
  X(geometry_msgs::msg::Point) X(geometry_msgs::msg::Vector3) X(geometry_msgs::msg::Quaternion)              \
  X(geometry_msgs::msg::Pose) X(geometry_msgs::msg::PoseStamped) X(geometry_msgs::msg::PoseWithCovariance)   \
  X(geometry_msgs::msg::Twist) X(geometry_msgs::msg::TwistWithCovariance) X(sensor_msgs::msg::Image)         \
  X(sensor_msgs::msg::CompressedImage) X(sensor_msgs::msg::RegionOfInterest) X(sensor_msgs::msg::CameraInfo) \
  X(sensor_msgs::msg::Imu) X(sensor_msgs::msg::Range) X(nav_msgs::msg::Odometry) X(nav_msgs::msg::Path)      \
  X(mav::core::Header) X(mav::msg::VehicleState) X(mav::msg::GroundTruth) X(mav::msg::CollisionEvent)        \
  X(mav::msg::InterventionEvent) X(mav::msg::TopicCount) X(mav::msg::StepAck) X(mav::msg::VoPose)            \
  X(mav::msg::DepthMap) X(mav::msg::OccupancyMap) X(mav::msg::ObstacleMap) X(mav::msg::TrajectoryPoint)      \
  X(mav::msg::Trajectory) X(mav::msg::AttitudeCommand) X(mav::msg::WindEstimate) X(mav::msg::Counter)        \
  X(mav::msg::Heartbeat) X(mav::msg::FrameShard)
