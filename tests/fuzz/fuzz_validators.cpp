// Harness: the checks a subscriber applies before a sample reaches a node, and the conversions
// nodes apply to what passed them. The first byte picks the target; the rest is a CDR payload of
// the message type the target reads (as it arrives off the network), except where noted.
//
//   0 runtime::check_image             then msgconv::to_gray_or_float when accepted
//   1 runtime::check_compressed_image  then msgconv::decode_to_gray when accepted
//   2 runtime::check_imu               then msgconv::to_imu_reading
//   3 runtime::check_camera_info       then msgconv::to_camera_model when accepted
//   4 runtime::check_range             then msgconv::to_range_reading
//   5 runtime::StampOrder: 8 bytes max jump, then int64 stamps (raw 8 bytes, or sec + nanosec
//     as a node converts header stamps, chosen per stamp by one byte)
//   6 controller::check_trajectory: 3 doubles vehicle position, int64 last stamp, then the
//     Trajectory CDR (converted as the controller node does)
//   7 sim::check_command and sim::AutopilotGuard: an AttitudeCommand CDR (converted as the sim
//     node does), submitted at a time from the payload
// A validator must return a reason or nothing; the conversion of an accepted message must not
// crash (msgconv's contract: it takes what the validators accepted).
#include <fastdds/rtps/common/SerializedPayload.h>

#include <cmath>
#include <cstring>

#include "controller_msgs.hpp"
#include "sim_msgs.hpp"
#include "fuzz_support.hpp"
#include "mav_controlPubSubTypes.h"
#include "mav_controller/trajectory_check.hpp"
#include "mav_msgconv/sensor_conversions.hpp"
#include "mav_planningPubSubTypes.h"
#include "mav_runtime/cdr_guard.hpp"
#include "mav_runtime/validators.hpp"
#include "mav_sim/autopilot_guard.hpp"
#include "sensor_msgsPubSubTypes.h"

namespace {

using eprosima::fastrtps::rtps::SerializedPayload_t;

template <class PubSubT>
bool decode(const mav::fuzz::Input& in, typename PubSubT::type& out) {
  PubSubT type;
  SerializedPayload_t payload(static_cast<std::uint32_t>(in.size));
  if (in.size > 0) std::memcpy(payload.data, in.data, in.size);
  payload.length = static_cast<std::uint32_t>(in.size);
  return mav::runtime::deserialize_guarded(type, &payload, &out);
}

template <class T>
bool take(mav::fuzz::Input& in, T& value) {
  if (in.size < sizeof(T)) return false;
  std::memcpy(&value, in.data, sizeof(T));
  in.data += sizeof(T);
  in.size -= sizeof(T);
  return true;
}

void fuzz_stamp_order(mav::fuzz::Input in) {
  std::int64_t max_jump_ns = 0;
  if (!take(in, max_jump_ns)) return;
  mav::runtime::StampOrder order(max_jump_ns);
  while (!in.empty()) {
    const std::uint8_t how = in.take_byte();
    std::int64_t t_ns = 0;
    if (how & 1) {
      std::int32_t sec = 0;
      std::uint32_t nanosec = 0;
      if (!take(in, sec) || !take(in, nanosec)) return;
      t_ns = mav::runtime::StampOrder::to_ns(sec, nanosec);
    } else if (!take(in, t_ns)) {
      return;
    }
    (void)order.check(t_ns);
  }
}

void fuzz_trajectory(mav::fuzz::Input in, bool has_last_stamp) {
  double pos[3];
  std::int64_t last_stamp_t_ns = 0;
  if (!take(in, pos[0]) || !take(in, pos[1]) || !take(in, pos[2]) || !take(in, last_stamp_t_ns)) return;
  mav::msg::Trajectory m;
  if (!decode<mav::msg::TrajectoryPubSubType>(in, m)) return;
  const auto check = mav::controller::check_trajectory(mav::controller::from_msg(m), Eigen::Vector3d(pos[0], pos[1], pos[2]),
                                                       has_last_stamp, last_stamp_t_ns, {});
  if (!check.ok()) (void)mav::controller::to_string(check.reason);
}

void fuzz_command(mav::fuzz::Input in) {
  double t_s = 0.0;
  if (!take(in, t_s)) return;
  mav::msg::AttitudeCommand m;
  if (!decode<mav::msg::AttitudeCommandPubSubType>(in, m)) return;
  const mav::sim::AttitudeSetpoint s = mav::sim::to_setpoint(m);
  const auto reason = mav::sim::check_command(s, {});
  if (reason) (void)mav::sim::to_string(*reason);
  // The guard's clock is the simulator's: finite and non-decreasing.
  if (!std::isfinite(t_s) || t_s < 0.0) return;
  mav::sim::AutopilotGuard guard;
  const auto submitted = guard.submit(s, t_s);
  if (submitted.has_value() != reason.has_value()) mav::fuzz::finding("AutopilotGuard::submit disagrees with check_command");
  (void)guard.active(t_s);
  (void)guard.active(t_s + 1.0);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  mav::fuzz::Input in{data, size};
  const std::uint8_t selector = in.take_byte();
  switch (selector % 8) {
    case 0: {
      sensor_msgs::msg::Image m;
      if (decode<sensor_msgs::msg::ImagePubSubType>(in, m) && !mav::runtime::check_image(m))
        (void)mav::msgconv::to_gray_or_float(m);
      break;
    }
    case 1: {
      sensor_msgs::msg::CompressedImage m;
      if (decode<sensor_msgs::msg::CompressedImagePubSubType>(in, m) && !mav::runtime::check_compressed_image(m))
        (void)mav::msgconv::decode_to_gray(m);
      break;
    }
    case 2: {
      sensor_msgs::msg::Imu m;
      if (decode<sensor_msgs::msg::ImuPubSubType>(in, m) && !mav::runtime::check_imu(m))
        (void)mav::msgconv::to_imu_reading(m);
      break;
    }
    case 3: {
      sensor_msgs::msg::CameraInfo m;
      if (decode<sensor_msgs::msg::CameraInfoPubSubType>(in, m) && !mav::runtime::check_camera_info(m)) {
        std::string error;
        (void)mav::msgconv::to_camera_model(m, error);
      }
      break;
    }
    case 4: {
      sensor_msgs::msg::Range m;
      if (decode<sensor_msgs::msg::RangePubSubType>(in, m) && !mav::runtime::check_range(m))
        (void)mav::msgconv::to_range_reading(m).valid();
      break;
    }
    case 5:
      fuzz_stamp_order(in);
      break;
    case 6:
      fuzz_trajectory(in, (selector & 0x80) != 0);
      break;
    case 7:
      fuzz_command(in);
      break;
  }
  return 0;
}
