#include "estimator_node_options.hpp"

namespace mav::state_estimator {

EstimatorNodeOptions EstimatorNodeOptions::from_config(const config::Node& node) {
  EstimatorNodeOptions o;
  if (node.is_null()) return o;
  node.reject_unknown_keys({"estimator", "imu_publish_rate_hz", "publish_odometry", "reorder_capacity", "checkpoint_file",
                            "checkpoint_period_s", "checkpoint_max_age_s", "catch_up_wait_s", "checkpoint_max_wait_s"});
  if (node.has("estimator")) o.estimator = StateEstimatorOptions::from_config(node.child("estimator"));
  o.imu_publish_rate_hz = node.get_double("imu_publish_rate_hz", o.imu_publish_rate_hz, {1.0, 10000.0});
  o.publish_odometry = node.get_bool("publish_odometry", o.publish_odometry);
  o.reorder_capacity = static_cast<std::size_t>(node.get_int("reorder_capacity", 32, {1, 100000}));
  o.checkpoint_file = node.get_string("checkpoint_file", o.checkpoint_file);
  o.checkpoint_period_s = node.get_double("checkpoint_period_s", o.checkpoint_period_s, {0.005, 10.0});
  o.checkpoint_max_age_s = node.get_double("checkpoint_max_age_s", o.checkpoint_max_age_s, {0.1, 600.0});
  o.catch_up_wait_s = node.get_double("catch_up_wait_s", o.catch_up_wait_s, {0.0, 10.0});
  o.checkpoint_max_wait_s = node.get_double("checkpoint_max_wait_s", o.checkpoint_max_wait_s, {0.0, 30.0});
  return o;
}

}  // namespace mav::state_estimator
