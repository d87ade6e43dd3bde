// Every IDL type of the system crosses a real DDS link (UDP loopback and shared memory, no
// in-process shortcut) through the runtime's typed wrappers and arrives field for field.
#include <fastdds/rtps/common/SerializedPayload.h>

#include <mutex>
#include <optional>

#include "builtin_interfacesPubSubTypes.h"
#include "dds_test_domain.hpp"
#include "geometry_msgsPubSubTypes.h"
#include "mav_controlPubSubTypes.h"
#include "mav_corePubSubTypes.h"
#include "mav_introspection/cdr_decoder.hpp"
#include "mav_introspection/idl_schema.hpp"
#include "mav_introspection/json_renderer.hpp"
#include "mav_mappingPubSubTypes.h"
#include "mav_perceptionPubSubTypes.h"
#include "mav_planningPubSubTypes.h"
#include "mav_runtime/pubsub.hpp"
#include "mav_simPubSubTypes.h"
#include "mav_statePubSubTypes.h"
#include "mav_systemPubSubTypes.h"
#include "nav_msgsPubSubTypes.h"
#include "random_cdr.hpp"
#include "rosgraph_msgsPubSubTypes.h"
#include "sensor_msgsPubSubTypes.h"
#include "std_msgsPubSubTypes.h"

using namespace mav;
using eprosima::fastrtps::rtps::SerializedPayload_t;

// Every struct in idl/. A new IDL type must be added here (the count is checked below).
#define MAV_ALL_IDL_TYPES(X)                                                                                     \
  X(builtin_interfaces::msg::Time) X(std_msgs::msg::Header) X(rosgraph_msgs::msg::Clock)                          \
  X(geometry_msgs::msg::Point) X(geometry_msgs::msg::Vector3) X(geometry_msgs::msg::Quaternion)                   \
  X(geometry_msgs::msg::Pose) X(geometry_msgs::msg::PoseStamped) X(geometry_msgs::msg::PoseWithCovariance)        \
  X(geometry_msgs::msg::Twist) X(geometry_msgs::msg::TwistWithCovariance) X(sensor_msgs::msg::Image)              \
  X(sensor_msgs::msg::CompressedImage) X(sensor_msgs::msg::RegionOfInterest) X(sensor_msgs::msg::CameraInfo)      \
  X(sensor_msgs::msg::Imu) X(sensor_msgs::msg::Range) X(nav_msgs::msg::Odometry) X(nav_msgs::msg::Path)           \
  X(mav::core::Header) X(mav::msg::VehicleState) X(mav::msg::GroundTruth) X(mav::msg::CollisionEvent) X(mav::msg::InterventionEvent) X(mav::msg::TopicCount) X(mav::msg::StepAck) \
  X(mav::msg::VoPose) X(mav::msg::DepthMap) X(mav::msg::OccupancyMap) X(mav::msg::ObstacleMap) X(mav::msg::TrajectoryPoint)                \
  X(mav::msg::Trajectory) X(mav::msg::AttitudeCommand) X(mav::msg::WindEstimate) X(mav::msg::Counter)             \
  X(mav::msg::Heartbeat) X(mav::msg::FrameShard)

namespace {

struct RoundTripCase {
  std::string idl_name;
  std::function<void(runtime::Participant&, runtime::Participant&, const std::vector<std::uint8_t>&,
                     const introspection::StructType&)>
      run;
};

/// Fills a T from random CDR, sends it from one participant to the other and checks the copy.
template <class PubSubT>
void round_trip(runtime::Participant& sender, runtime::Participant& receiver, const std::vector<std::uint8_t>& cdr,
                const introspection::StructType& schema) {
  using T = typename PubSubT::type;
  PubSubT type;
  SerializedPayload_t in(static_cast<std::uint32_t>(cdr.size()));
  std::memcpy(in.data, cdr.data(), cdr.size());
  in.length = static_cast<std::uint32_t>(cdr.size());
  T original;
  ASSERT_TRUE(type.deserialize(&in, &original)) << schema.name;

  const std::string topic = "test/roundtrip/" + std::string(type.getName());
  std::mutex mutex;
  std::optional<T> received;
  auto sub = runtime::make_subscriber<PubSubT>(receiver, topic, "state", [&](const T& m, const runtime::ReceiveInfo&) {
    std::lock_guard<std::mutex> lock(mutex);
    received = m;
  });
  auto pub = runtime::make_publisher<PubSubT>(sender, topic, "state");
  ASSERT_TRUE(pub.wait_for_subscribers(1, std::chrono::seconds(10))) << schema.name;
  ASSERT_TRUE(sub.wait_for_publishers(1, std::chrono::seconds(10))) << schema.name;
  ASSERT_TRUE(pub.publish(original)) << schema.name;
  ASSERT_TRUE(test::wait_until([&] {
    std::lock_guard<std::mutex> lock(mutex);
    return received.has_value();
  })) << schema.name << " never arrived";

  std::lock_guard<std::mutex> lock(mutex);
  EXPECT_TRUE(*received == original) << schema.name << " arrived different";
  // Field for field, independently of the generated operator==: decode what we sent and what
  // came back with the IDL-driven decoder and compare every value.
  SerializedPayload_t out(type.getSerializedSizeProvider(&*received)());
  ASSERT_TRUE(type.serialize(&*received, &out));
  const auto sent_json = introspection::to_json(introspection::decode_cdr(cdr, schema));
  const auto got_json = introspection::to_json(
      introspection::decode_cdr(std::span<const std::uint8_t>(out.data, out.length), schema));
  EXPECT_EQ(sent_json, got_json) << schema.name;
}

std::vector<RoundTripCase> all_cases() {
  std::vector<RoundTripCase> cases;
#define MAV_ADD_CASE(T) cases.push_back({#T, &round_trip<T##PubSubType>});
  MAV_ALL_IDL_TYPES(MAV_ADD_CASE)
#undef MAV_ADD_CASE
  return cases;
}

}  // namespace

class IdlRoundTrip : public ::testing::TestWithParam<runtime::Transport> {};

TEST_P(IdlRoundTrip, EveryTypeArrivesFieldForField) {
  const auto schemas = introspection::SchemaSet::from_embedded();
  test::DdsPair dds(GetParam());
  test::RandomCdrWriter random(20261212);
  for (const auto& c : all_cases()) {
    SCOPED_TRACE(c.idl_name);
    const auto& schema = schemas.get_struct(c.idl_name);
    c.run(*dds.sender, *dds.receiver, random.sample(schema), schema);
  }
}

TEST(IdlRoundTrip, EveryIdlStructIsCovered) {
  const auto schemas = introspection::SchemaSet::from_embedded();
  std::vector<std::string> listed;
  for (const auto& c : all_cases()) listed.push_back(c.idl_name);
  for (const auto& name : schemas.struct_names()) {
    EXPECT_NE(std::find(listed.begin(), listed.end(), name), listed.end()) << name << " is not round-trip tested";
  }
}

TEST(IdlRoundTrip, RosTypeNamesForStandardStreams) {
  EXPECT_EQ(std::string(sensor_msgs::msg::ImagePubSubType().getName()), "sensor_msgs::msg::dds_::Image_");
  EXPECT_EQ(std::string(nav_msgs::msg::OdometryPubSubType().getName()), "nav_msgs::msg::dds_::Odometry_");
  EXPECT_TRUE(mav::msg::HeartbeatPubSubType().m_isGetKeyDefined);
  EXPECT_FALSE(sensor_msgs::msg::ImagePubSubType().m_isGetKeyDefined);
}

INSTANTIATE_TEST_SUITE_P(Transports, IdlRoundTrip, ::testing::Values(runtime::Transport::kUdp, runtime::Transport::kShm),
                         [](const auto& info) { return std::string(runtime::to_string(info.param)); });
