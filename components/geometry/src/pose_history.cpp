#include "mav_geometry/pose_history.hpp"

#include <algorithm>

namespace mav::geometry {

PoseSampleStatus PoseHistory::add(std::int64_t t_ns, const Eigen::Isometry3d& T_world_body) {
  if (!T_world_body.matrix().allFinite()) return PoseSampleStatus::kNonFinite;
  if (!samples_.empty() && t_ns <= samples_.back().t_ns) return PoseSampleStatus::kOutOfOrder;
  Eigen::Quaterniond q(T_world_body.linear());
  q.normalize();
  samples_.push_back({t_ns, T_world_body.translation(), q});
  while (samples_.size() > capacity_) samples_.pop_front();
  return PoseSampleStatus::kAccepted;
}

std::optional<Eigen::Isometry3d> PoseHistory::at(std::int64_t t_ns, std::int64_t max_extrapolation_ns) const {
  if (samples_.empty()) return std::nullopt;
  const auto make = [](const Eigen::Vector3d& p, const Eigen::Quaterniond& q) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = q.toRotationMatrix();
    T.translation() = p;
    return T;
  };
  const Sample& first = samples_.front();
  const Sample& last = samples_.back();
  if (t_ns <= first.t_ns) {
    if (first.t_ns - t_ns > max_extrapolation_ns) return std::nullopt;
    return make(first.p, first.q);
  }
  if (t_ns >= last.t_ns) {
    if (t_ns - last.t_ns > max_extrapolation_ns) return std::nullopt;
    return make(last.p, last.q);
  }
  const auto after = std::lower_bound(samples_.begin(), samples_.end(), t_ns,
                                      [](const Sample& s, std::int64_t t) { return s.t_ns < t; });
  const Sample& b = *after;
  const Sample& a = *(after - 1);
  const double f = static_cast<double>(t_ns - a.t_ns) / static_cast<double>(b.t_ns - a.t_ns);
  return make(a.p + f * (b.p - a.p), a.q.slerp(f, b.q));
}

std::optional<std::int64_t> PoseHistory::newest_t_ns() const {
  if (samples_.empty()) return std::nullopt;
  return samples_.back().t_ns;
}

std::optional<std::int64_t> PoseHistory::oldest_t_ns() const {
  if (samples_.empty()) return std::nullopt;
  return samples_.front().t_ns;
}

}  // namespace mav::geometry
