#pragma once
// A bounded, time-ordered history of poses (world <- body) for looking up where the vehicle was
// when a measurement was taken: the mapper places a depth map with the pose at its keyframe's
// stamp, which may be a second old by the time the map arrives over the link.
#include <cstddef>
#include <cstdint>
#include <deque>
#include <optional>

#include <Eigen/Geometry>

namespace mav::geometry {

enum class PoseSampleStatus { kAccepted, kNonFinite, kOutOfOrder };

class PoseHistory {
 public:
  /// capacity: samples kept (the oldest go first), e.g. 10 s of a 200 Hz state stream.
  explicit PoseHistory(std::size_t capacity = 2048) : capacity_(capacity) {}

  /// Refuses non-finite poses and stamps not after the newest (a replayed or reordered sample).
  PoseSampleStatus add(std::int64_t t_ns, const Eigen::Isometry3d& T_world_body);

  /// The pose at t_ns: translation interpolated linearly and rotation by slerp between the two
  /// samples around it; the nearest end sample when t_ns lies at most max_extrapolation_ns
  /// outside the span; nullopt otherwise (too old, too new, or empty).
  std::optional<Eigen::Isometry3d> at(std::int64_t t_ns, std::int64_t max_extrapolation_ns) const;

  std::optional<std::int64_t> newest_t_ns() const;
  std::optional<std::int64_t> oldest_t_ns() const;
  std::size_t size() const { return samples_.size(); }
  void clear() { samples_.clear(); }

 private:
  struct Sample {
    std::int64_t t_ns;
    Eigen::Vector3d p;
    Eigen::Quaterniond q;
  };
  std::deque<Sample> samples_;
  std::size_t capacity_;
};

}  // namespace mav::geometry
