#pragma once
// The messages the DDS benchmarks send (mav bench dds, with and without security): a 640x480
// mono image, a vehicle state and a 3 s trajectory, each carrying the benchmark's sequence
// number in a header field so the receiver can tell which one arrived.
#include <cstdint>

#include "mav_planningPubSubTypes.h"
#include "mav_statePubSubTypes.h"
#include "sensor_msgsPubSubTypes.h"

namespace mav::runtime::bench {

inline void set_seq(sensor_msgs::msg::Image& m, std::uint32_t s) { m.header().stamp().nanosec(s); }
inline std::uint32_t get_seq(const sensor_msgs::msg::Image& m) { return m.header().stamp().nanosec(); }
inline void set_seq(msg::VehicleState& m, std::uint32_t s) { m.header().seq(s); }
inline std::uint32_t get_seq(const msg::VehicleState& m) { return m.header().seq(); }
inline void set_seq(msg::Trajectory& m, std::uint32_t s) { m.header().seq(s); }
inline std::uint32_t get_seq(const msg::Trajectory& m) { return m.header().seq(); }

/// make_message(static_cast<M*>(nullptr)): the benchmark's sample of type M.
inline sensor_msgs::msg::Image make_message(sensor_msgs::msg::Image*) {
  sensor_msgs::msg::Image m;
  m.width(640);
  m.height(480);
  m.step(640);
  m.encoding("mono8");
  m.data().resize(640 * 480);
  for (std::size_t i = 0; i < m.data().size(); ++i) m.data()[i] = static_cast<std::uint8_t>(i * 31);
  return m;
}
inline msg::VehicleState make_message(msg::VehicleState*) {
  msg::VehicleState m;
  m.vehicle_id("mav1");
  m.pos_w_m({1, 2, 3});
  m.valid(true);
  return m;
}
inline msg::Trajectory make_message(msg::Trajectory*) {
  msg::Trajectory m;
  m.vehicle_id("mav1");
  m.library_index(17);
  m.points().resize(30);  // a 3 s plan at 10 Hz, as the planner sends
  return m;
}

}  // namespace mav::runtime::bench
