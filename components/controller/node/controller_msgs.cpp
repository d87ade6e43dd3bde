#include "controller_msgs.hpp"

namespace mav::controller {

VehicleStateInput from_msg(const msg::VehicleState& m) {
  VehicleStateInput s;
  s.t_ns = m.header().t_ns();
  s.pos_w_m = Eigen::Vector3d(m.pos_w_m()[0], m.pos_w_m()[1], m.pos_w_m()[2]);
  s.vel_w_mps = Eigen::Vector3d(m.vel_w_mps()[0], m.vel_w_mps()[1], m.vel_w_mps()[2]);
  s.yaw_rad = m.yaw_rad();
  s.valid = m.valid();
  return s;
}

Trajectory from_msg(const msg::Trajectory& m) {
  Trajectory t;
  t.stamp_t_ns = m.header().t_ns();
  t.start_t_ns = m.start_t_ns();
  t.library_index = m.library_index();
  t.points.reserve(m.points().size());
  for (const auto& p : m.points()) {
    TrajectoryPoint q;
    q.t_from_start_s = p.t_from_start_s();
    q.pos_w_m = Eigen::Vector3d(p.pos_w_m()[0], p.pos_w_m()[1], p.pos_w_m()[2]);
    q.vel_w_mps = Eigen::Vector3d(p.vel_w_mps()[0], p.vel_w_mps()[1], p.vel_w_mps()[2]);
    q.yaw_rad = p.yaw_rad();
    t.points.push_back(q);
  }
  return t;
}

}  // namespace mav::controller
