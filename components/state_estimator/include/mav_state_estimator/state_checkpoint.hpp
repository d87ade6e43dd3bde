#pragma once
// The estimator's state on disk, so that a restarted state estimator goes on in the same frame
// (issue 9's fault campaign). Everything downstream — the direct VO's scale, the maps, the
// planner's trajectories, the controller — lives in the estimator's world frame, whose origin is
// the take-off point; a restart from the origin would move the whole world under the vehicle.
// The node writes one every checkpoint_period_s; a new instance starts from it and replays the
// inputs the sensors kept since (their transient-local history) to come back to the present.
//
// File: one line "mav_state_checkpoint 1 t_ns px py pz vx vy vz qx qy qz qw\n", written to a
// temporary name and renamed, so a reader sees a whole checkpoint or the previous one.
#include <cstdint>
#include <optional>
#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace mav::state_estimator {

struct StateCheckpoint {
  std::int64_t t_ns = 0;
  Eigen::Vector3d pos_w_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d vel_w_mps = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_world_body = Eigen::Quaterniond::Identity();
};

/// Writes `path` (via a temporary beside it and a rename, mav_files). Throws std::runtime_error
/// naming the file and the system error.
void write_checkpoint(const std::string& path, const StateCheckpoint& checkpoint);

/// The checkpoint in `path`; nothing when there is none. Throws std::runtime_error naming the file
/// and what is wrong for one that cannot be used (not a checkpoint, another version, a
/// non-finite value, a quaternion far from unit length).
std::optional<StateCheckpoint> read_checkpoint(const std::string& path);

}  // namespace mav::state_estimator
