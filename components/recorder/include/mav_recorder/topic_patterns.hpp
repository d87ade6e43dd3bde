#pragma once
// Which topics a recording or a replay takes: shell-style patterns (fnmatch: * ? [..]) matched
// against the DDS name (rt/mav1/imu) and the ROS 2 name (/mav1/imu) alike.
#include <string>
#include <vector>

namespace mav::recorder {

/// "rt/mav1/imu" -> "/mav1/imu"; names without the "rt/" prefix are returned unchanged.
std::string ros_topic_name(const std::string& dds_name);

/// True when `patterns` is empty (everything) or one of them matches either name of the topic.
bool topic_selected(const std::vector<std::string>& patterns, const std::string& dds_name);

/// The patterns that match none of `topics` (DDS names), in the order given.
std::vector<std::string> unmatched_patterns(const std::vector<std::string>& patterns,
                                            const std::vector<std::string>& topics);

/// "pattern '/x/*' matches no topic; topics present: /mav1/imu, /mav1/state" for the refusal.
std::string describe_unmatched(const std::vector<std::string>& unmatched, const std::vector<std::string>& topics);

}  // namespace mav::recorder
