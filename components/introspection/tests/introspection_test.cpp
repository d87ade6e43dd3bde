// Round trips: fill generated types, serialize them with their PubSubType exactly as Fast DDS puts
// them on the wire, decode the bytes with nothing but the IDL text, compare field for field.
#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "builtin_interfacesPubSubTypes.h"
#include "geometry_msgsPubSubTypes.h"
#include "mav_controlPubSubTypes.h"
#include "mav_corePubSubTypes.h"
#include "mav_introspection/cdr_decoder.hpp"
#include "mav_introspection/idl_schema.hpp"
#include "mav_introspection/json_renderer.hpp"
#include "mav_introspection/text_renderer.hpp"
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

using mav::introspection::CdrError;
using mav::introspection::decode_cdr;
using mav::introspection::decode_sample;
using mav::introspection::SchemaSet;
using mav::introspection::Value;

namespace {

using Bytes = std::vector<std::uint8_t>;

// What a DataWriter sends: the PubSubType's serialization into a SerializedPayload_t.
template <class PubSub, class Msg>
Bytes serialize(Msg& msg) {
  PubSub type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&msg)());
  EXPECT_TRUE(type.serialize(&msg, &payload));
  return Bytes(payload.data, payload.data + payload.length);
}

// The same sample in big-endian CDR (0x00 0x00), which other DDS vendors may send.
template <class Msg>
Bytes serialize_big_endian(const Msg& msg) {
  std::vector<char> buffer(Msg::getCdrSerializedSize(msg) + 64);
  eprosima::fastcdr::FastBuffer fast(buffer.data(), buffer.size());
  eprosima::fastcdr::Cdr cdr(fast, eprosima::fastcdr::Cdr::BIG_ENDIANNESS, eprosima::fastcdr::Cdr::DDS_CDR);
  cdr.serialize_encapsulation();
  msg.serialize(cdr);
  return Bytes(buffer.begin(), buffer.begin() + static_cast<std::ptrdiff_t>(cdr.getSerializedDataLength()));
}

template <class T>
std::vector<T> as_vector(const Value& v) {
  return v.to_vector<T>();
}

template <class T, std::size_t N>
std::vector<T> as_vector(const std::array<T, N>& a) {
  return std::vector<T>(a.begin(), a.end());
}

std_msgs::msg::Header ros_header(std::int32_t sec, std::uint32_t nanosec, const std::string& frame) {
  std_msgs::msg::Header h;
  h.stamp().sec(sec);
  h.stamp().nanosec(nanosec);
  h.frame_id(frame);
  return h;
}

mav::core::Header mav_header(std::int64_t t_ns, std::uint32_t seq, const std::string& frame) {
  mav::core::Header h;
  h.t_ns(t_ns);
  h.seq(seq);
  h.frame_id(frame);
  return h;
}

void expect_ros_header(const Value& v, std::int32_t sec, std::uint32_t nanosec, const std::string& frame) {
  EXPECT_EQ(v.type_name(), "std_msgs::msg::Header");
  EXPECT_EQ(v["stamp"].type_name(), "builtin_interfaces::msg::Time");
  EXPECT_EQ(v["stamp"]["sec"].as_int(), sec);
  EXPECT_EQ(v["stamp"]["sec"].primitive(), mav::introspection::Primitive::Int32);
  EXPECT_EQ(v["stamp"]["nanosec"].as_uint(), nanosec);
  EXPECT_EQ(v["frame_id"].as_string(), frame);
}

void expect_mav_header(const Value& v, std::int64_t t_ns, std::uint32_t seq, const std::string& frame) {
  EXPECT_EQ(v.type_name(), "mav::core::Header");
  EXPECT_EQ(v["t_ns"].as_int(), t_ns);
  EXPECT_EQ(v["seq"].as_uint(), seq);
  EXPECT_EQ(v["frame_id"].as_string(), frame);
}

std::vector<std::string> field_names(const Value& v) {
  std::vector<std::string> out;
  for (const auto& f : v.fields()) out.push_back(f.name);
  return out;
}

sensor_msgs::msg::Image test_image() {
  sensor_msgs::msg::Image img;
  img.header(ros_header(1700000000, 123456789, "cam_front"));
  img.height(480);
  img.width(640);
  img.encoding("mono8");
  img.is_bigendian(0);
  img.step(640);
  img.data().resize(640 * 480);
  for (std::size_t i = 0; i < img.data().size(); ++i) img.data()[i] = static_cast<std::uint8_t>((i * 7 + 3) % 256);
  return img;
}

mav::msg::Heartbeat test_heartbeat() {
  mav::msg::Heartbeat hb;
  hb.vehicle_id("mav1");
  hb.component_name("direct_vo");
  hb.header(mav_header(-1234567890123LL, 42, "body"));
  hb.state(mav::msg::COMPONENT_DEGRADED);
  hb.detail("tracking weak: 12% pixels");
  hb.uptime_ms((std::uint64_t{1} << 60) + 7);  // above 2^53: must stay exact
  hb.cpu_percent(37.25f);
  hb.rss_bytes(123456789012ULL);
  for (int i = 0; i < 3; ++i) {
    mav::msg::Counter c;
    c.name("image.rejected." + std::to_string(i));
    c.value(1000u * static_cast<unsigned>(i) + 1);
    hb.counters().push_back(c);
  }
  return hb;
}

}  // namespace

TEST(Introspection, ImageDecodesFieldForField) {
  const SchemaSet schemas = SchemaSet::from_embedded();
  sensor_msgs::msg::Image img = test_image();
  const Bytes bytes = serialize<sensor_msgs::msg::ImagePubSubType>(img);

  const auto sample = decode_sample(bytes, schemas.get_struct("sensor_msgs::msg::Image"));
  EXPECT_TRUE(sample.little_endian);
  EXPECT_EQ(sample.body_bytes_used + 4, bytes.size());
  EXPECT_EQ(sample.trailing_bytes, 0u);
  const Value& v = sample.value;
  EXPECT_EQ(v.type_name(), "sensor_msgs::msg::Image");
  EXPECT_EQ(field_names(v), (std::vector<std::string>{"header", "height", "width", "encoding", "is_bigendian",
                                                      "step", "data"}));
  expect_ros_header(v["header"], 1700000000, 123456789, "cam_front");
  EXPECT_EQ(v["height"].as_uint(), 480u);
  EXPECT_EQ(v["width"].as_uint(), 640u);
  EXPECT_EQ(v["encoding"].as_string(), "mono8");
  EXPECT_EQ(v["is_bigendian"].as_uint(), 0u);
  EXPECT_EQ(v["step"].as_uint(), 640u);
  ASSERT_EQ(v["data"].kind(), Value::Kind::PrimitiveArray);
  EXPECT_EQ(v["data"].size(), 640u * 480u);
  EXPECT_EQ(as_vector<std::uint8_t>(v["data"]), img.data());
  EXPECT_EQ(v.at_path("header.stamp.nanosec").as_uint(), 123456789u);
}

TEST(Introspection, ImageTextSummarisesDataOnOneLine) {
  const SchemaSet schemas = SchemaSet::from_embedded();
  sensor_msgs::msg::Image img = test_image();
  const std::string text = mav::introspection::to_text(
      decode_cdr(serialize<sensor_msgs::msg::ImagePubSubType>(img), schemas.get_struct("sensor_msgs::msg::Image")));

  double sum = 0;
  for (const auto b : img.data()) sum += b;
  char mean[32];
  std::snprintf(mean, sizeof(mean), "%.6g", sum / static_cast<double>(img.data().size()));
  const std::string expected =
      "header:\n"
      "  stamp:\n"
      "    sec: 1700000000\n"
      "    nanosec: 123456789\n"
      "  frame_id: cam_front\n"
      "height: 480\n"
      "width: 640\n"
      "encoding: mono8\n"
      "is_bigendian: 0\n"
      "step: 640\n"
      "data: <307200 x octet> min 0 max 255 mean " +
      std::string(mean) + " first [3, 10, 17, ...]\n";
  EXPECT_EQ(text, expected);
  EXPECT_LT(text.size(), 400u);
}

TEST(Introspection, CameraInfoDecodesArraysAndNestedStruct) {
  const SchemaSet schemas = SchemaSet::from_embedded();
  sensor_msgs::msg::CameraInfo ci;
  ci.header(ros_header(5, 6, "cam_front"));
  ci.height(480);
  ci.width(640);
  ci.distortion_model("plumb_bob");
  ci.d({-0.28, 0.07, 0.001, -0.0002, 0.0});
  ci.k({525.0, 0.0, 319.5, 0.0, 525.0, 239.5, 0.0, 0.0, 1.0});
  ci.r({1, 0, 0, 0, 1, 0, 0, 0, 1});
  ci.p({525.0, 0.0, 319.5, 0.1, 0.0, 525.0, 239.5, 0.2, 0.0, 0.0, 1.0, 0.3});
  ci.binning_x(2);
  ci.binning_y(3);
  ci.roi().x_offset(10);
  ci.roi().y_offset(20);
  ci.roi().height(100);
  ci.roi().width(200);
  ci.roi().do_rectify(true);

  const Value v = decode_cdr(serialize<sensor_msgs::msg::CameraInfoPubSubType>(ci),
                             schemas.get_struct("sensor_msgs::msg::CameraInfo"));
  expect_ros_header(v["header"], 5, 6, "cam_front");
  EXPECT_EQ(v["height"].as_uint(), 480u);
  EXPECT_EQ(v["width"].as_uint(), 640u);
  EXPECT_EQ(v["distortion_model"].as_string(), "plumb_bob");
  EXPECT_EQ(as_vector<double>(v["d"]), ci.d());
  EXPECT_EQ(as_vector<double>(v["k"]), as_vector(ci.k()));
  EXPECT_EQ(as_vector<double>(v["r"]), as_vector(ci.r()));
  EXPECT_EQ(as_vector<double>(v["p"]), as_vector(ci.p()));
  EXPECT_EQ(v["p"].size(), 12u);
  EXPECT_EQ(v["binning_x"].as_uint(), 2u);
  EXPECT_EQ(v["binning_y"].as_uint(), 3u);
  const Value& roi = v["roi"];
  EXPECT_EQ(roi.type_name(), "sensor_msgs::msg::RegionOfInterest");
  EXPECT_EQ(roi["x_offset"].as_uint(), 10u);
  EXPECT_EQ(roi["y_offset"].as_uint(), 20u);
  EXPECT_EQ(roi["height"].as_uint(), 100u);
  EXPECT_EQ(roi["width"].as_uint(), 200u);
  EXPECT_TRUE(roi["do_rectify"].as_bool());
}

TEST(Introspection, PathDecodesSequenceOfStructsWithEscapedMember) {
  const SchemaSet schemas = SchemaSet::from_embedded();
  nav_msgs::msg::Path path;
  path.header(ros_header(100, 200, "world"));
  for (int i = 0; i < 2; ++i) {
    geometry_msgs::msg::PoseStamped ps;
    ps.header(ros_header(100 + i, 300 + static_cast<std::uint32_t>(i), "world"));
    ps.pose().position().x(1.5 + i);
    ps.pose().position().y(-2.25 * i);
    ps.pose().position().z(3.0);
    ps.pose().orientation().x(0.0);
    ps.pose().orientation().y(0.0);
    ps.pose().orientation().z(std::sin(0.1 * i));
    ps.pose().orientation().w(std::cos(0.1 * i));
    path.poses().push_back(ps);
  }

  const Value v =
      decode_cdr(serialize<nav_msgs::msg::PathPubSubType>(path), schemas.get_struct("nav_msgs::msg::Path"));
  expect_ros_header(v["header"], 100, 200, "world");
  const Value& poses = v["poses"];
  ASSERT_EQ(poses.kind(), Value::Kind::Array);
  EXPECT_EQ(poses.element_type(), "geometry_msgs::msg::PoseStamped");
  ASSERT_EQ(poses.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    const auto& want = path.poses()[i];
    const Value& got = poses[i];
    expect_ros_header(got["header"], want.header().stamp().sec(), want.header().stamp().nanosec(), "world");
    // `_pose` in the IDL is the member `pose`.
    EXPECT_EQ(field_names(got), (std::vector<std::string>{"header", "pose"}));
    EXPECT_EQ(got.at_path("pose.position.x").as_double(), want.pose().position().x());
    EXPECT_EQ(got.at_path("pose.position.y").as_double(), want.pose().position().y());
    EXPECT_EQ(got.at_path("pose.position.z").as_double(), want.pose().position().z());
    EXPECT_EQ(got.at_path("pose.orientation.x").as_double(), want.pose().orientation().x());
    EXPECT_EQ(got.at_path("pose.orientation.z").as_double(), want.pose().orientation().z());
    EXPECT_EQ(got.at_path("pose.orientation.w").as_double(), want.pose().orientation().w());
  }
}

TEST(Introspection, HeartbeatDecodesEnumCountersAndExact64BitValues) {
  const SchemaSet schemas = SchemaSet::from_embedded();
  mav::msg::Heartbeat hb = test_heartbeat();
  const Value v =
      decode_cdr(serialize<mav::msg::HeartbeatPubSubType>(hb), schemas.get_struct("mav::msg::Heartbeat"));
  EXPECT_EQ(v["vehicle_id"].as_string(), "mav1");
  EXPECT_EQ(v["component_name"].as_string(), "direct_vo");
  expect_mav_header(v["header"], -1234567890123LL, 42, "body");
  ASSERT_EQ(v["state"].kind(), Value::Kind::Enum);
  EXPECT_EQ(v["state"].type_name(), "mav::msg::ComponentState");
  EXPECT_EQ(v["state"].enum_value(), static_cast<std::uint32_t>(mav::msg::COMPONENT_DEGRADED));
  EXPECT_EQ(v["state"].enumerator(), "COMPONENT_DEGRADED");
  EXPECT_EQ(v["detail"].as_string(), hb.detail());
  EXPECT_EQ(v["uptime_ms"].as_uint(), hb.uptime_ms());
  EXPECT_EQ(v["cpu_percent"].as_double(), 37.25);
  EXPECT_EQ(v["cpu_percent"].primitive(), mav::introspection::Primitive::Float32);
  EXPECT_EQ(v["rss_bytes"].as_uint(), 123456789012ULL);
  const Value& counters = v["counters"];
  ASSERT_EQ(counters.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(counters[i].type_name(), "mav::msg::Counter");
    EXPECT_EQ(counters[i]["name"].as_string(), hb.counters()[i].name());
    EXPECT_EQ(counters[i]["value"].as_uint(), hb.counters()[i].value());
  }
  // JSON keeps the 64-bit values exact and names the enumerator.
  const auto json = mav::introspection::to_json(v);
  EXPECT_EQ(json["uptime_ms"].get<std::uint64_t>(), hb.uptime_ms());
  EXPECT_EQ(json["header"]["t_ns"].get<std::int64_t>(), -1234567890123LL);
  EXPECT_EQ(json["state"], "COMPONENT_DEGRADED");
  EXPECT_EQ(json["counters"][2]["name"], "image.rejected.2");
}

TEST(Introspection, BigEndianPayloadDecodesTheSame) {
  const SchemaSet schemas = SchemaSet::from_embedded();
  const auto& type = schemas.get_struct("mav::msg::Heartbeat");
  mav::msg::Heartbeat hb = test_heartbeat();
  const Bytes le = serialize<mav::msg::HeartbeatPubSubType>(hb);
  const Bytes be = serialize_big_endian(hb);
  ASSERT_EQ(be[1], 0x00);
  ASSERT_NE(le, be);
  const auto sample = decode_sample(be, type);
  EXPECT_FALSE(sample.little_endian);
  EXPECT_EQ(mav::introspection::to_json(sample.value), mav::introspection::to_json(decode_cdr(le, type)));

  mav::msg::DepthMap dm;
  dm.inv_depth_per_m({0.5f, 0.25f, -1.0f});
  const auto& dm_type = schemas.get_struct("mav::msg::DepthMap");
  EXPECT_EQ(as_vector<float>(decode_cdr(serialize_big_endian(dm), dm_type)["inv_depth_per_m"]),
            dm.inv_depth_per_m());
}

TEST(Introspection, DepthMapDecodesFloatSequencesAndArrays) {
  const SchemaSet schemas = SchemaSet::from_embedded();
  mav::msg::DepthMap dm;
  dm.vehicle_id("mav2");
  dm.header(mav_header(1'000'000'000LL, 7, "cam_front"));
  dm.keyframe_id(99);
  dm.width(4);
  dm.height(3);
  dm.fx_px(100.5);
  dm.fy_px(101.5);
  dm.cx_px(2.0);
  dm.cy_px(1.5);
  dm.keyframe_pos_w_m({1.0, 2.0, 3.0});
  dm.keyframe_quat_w_c({0.0, 0.0, 0.70710678, 0.70710678});
  dm.scale_m_per_unit(0.8f);
  for (int i = 0; i < 12; ++i) {
    dm.pixel_index().push_back(static_cast<std::uint32_t>(3 * i + 1));
    dm.inv_depth_per_m().push_back(i % 5 == 0 ? 0.0f : 0.1f * static_cast<float>(i));
    dm.inv_depth_var().push_back(0.001f * static_cast<float>(i));
  }
  dm.inv_depth_per_m()[3] = std::numeric_limits<float>::quiet_NaN();

  const Value v =
      decode_cdr(serialize<mav::msg::DepthMapPubSubType>(dm), schemas.get_struct("mav::msg::DepthMap"));
  EXPECT_EQ(v["vehicle_id"].as_string(), "mav2");
  expect_mav_header(v["header"], 1'000'000'000LL, 7, "cam_front");
  EXPECT_EQ(v["keyframe_id"].as_uint(), 99u);
  EXPECT_EQ(v["width"].as_uint(), 4u);
  EXPECT_EQ(v["height"].as_uint(), 3u);
  EXPECT_EQ(v["fx_px"].as_double(), 100.5);
  EXPECT_EQ(v["fy_px"].as_double(), 101.5);
  EXPECT_EQ(v["cx_px"].as_double(), 2.0);
  EXPECT_EQ(v["cy_px"].as_double(), 1.5);
  EXPECT_EQ(as_vector<double>(v["keyframe_pos_w_m"]), as_vector(dm.keyframe_pos_w_m()));
  EXPECT_EQ(as_vector<double>(v["keyframe_quat_w_c"]), as_vector(dm.keyframe_quat_w_c()));
  EXPECT_EQ(static_cast<float>(v["scale_m_per_unit"].as_double()), 0.8f);
  EXPECT_EQ(as_vector<std::uint32_t>(v["pixel_index"]), dm.pixel_index());
  const auto inv = as_vector<float>(v["inv_depth_per_m"]);
  ASSERT_EQ(inv.size(), 12u);
  for (std::size_t i = 0; i < inv.size(); ++i) {
    if (i == 3) {
      EXPECT_TRUE(std::isnan(inv[i]));
    } else {
      EXPECT_EQ(inv[i], dm.inv_depth_per_m()[i]) << i;
    }
  }
  EXPECT_EQ(as_vector<float>(v["inv_depth_var"]), dm.inv_depth_var());
  EXPECT_THROW(v["inv_depth_var"].to_vector<double>(), std::logic_error);  // float, not double
}

TEST(Introspection, TrajectoryAndVehicleStateDecode) {
  const SchemaSet schemas = SchemaSet::from_embedded();
  mav::msg::Trajectory tr;
  tr.vehicle_id("mav1");
  tr.header(mav_header(5, 6, "world"));
  tr.start_t_ns(77);
  tr.library_index(-1);
  tr.collision_cost(0.5f);
  tr.goal_cost(2.5f);
  for (int i = 0; i < 20; ++i) {
    mav::msg::TrajectoryPoint p;
    p.t_from_start_s(0.1 * i);
    p.pos_w_m({1.0 * i, 2.0, 3.0});
    p.vel_w_mps({0.5, 0.0, -0.5 * i});
    p.yaw_rad(0.01 * i);
    tr.points().push_back(p);
  }
  const Value t = decode_cdr(serialize<mav::msg::TrajectoryPubSubType>(tr), schemas.get_struct("mav::msg::Trajectory"));
  EXPECT_EQ(t["start_t_ns"].as_int(), 77);
  EXPECT_EQ(t["library_index"].as_int(), -1);
  EXPECT_EQ(t["goal_cost"].as_double(), 2.5);
  ASSERT_EQ(t["points"].size(), 20u);
  for (std::size_t i = 0; i < 20; ++i) {
    EXPECT_EQ(t["points"][i]["t_from_start_s"].as_double(), tr.points()[i].t_from_start_s());
    EXPECT_EQ(as_vector<double>(t["points"][i]["pos_w_m"]), as_vector(tr.points()[i].pos_w_m()));
    EXPECT_EQ(as_vector<double>(t["points"][i]["vel_w_mps"]), as_vector(tr.points()[i].vel_w_mps()));
    EXPECT_EQ(t["points"][i]["yaw_rad"].as_double(), tr.points()[i].yaw_rad());
  }

  mav::msg::VehicleState vs;
  vs.vehicle_id("mav3");
  for (std::size_t i = 0; i < 49; ++i) vs.covariance()[i] = 0.5 * static_cast<double>(i);
  vs.source(mav::msg::STATE_IMU_PROPAGATED);
  vs.valid(true);
  vs.height_agl_m(1.75);
  const Value s =
      decode_cdr(serialize<mav::msg::VehicleStatePubSubType>(vs), schemas.get_struct("mav::msg::VehicleState"));
  EXPECT_EQ(as_vector<double>(s["covariance"]), as_vector(vs.covariance()));
  EXPECT_EQ(s["source"].enumerator(), "STATE_IMU_PROPAGATED");
  EXPECT_TRUE(s["valid"].as_bool());
  EXPECT_EQ(s["height_agl_m"].as_double(), 1.75);
}

namespace {

// Every generated type: found under its DDS name, keyed exactly when fastddsgen keys it, and a
// default sample decodes using every byte the serializer wrote.
template <class PubSub, class Msg>
void check_generated_type(const SchemaSet& schemas) {
  PubSub type;
  const std::string dds_name = type.getName();
  SCOPED_TRACE(dds_name);
  const auto* s = schemas.find_struct(dds_name);
  ASSERT_NE(s, nullptr);
  EXPECT_EQ(mav::introspection::dds_name_from_idl(s->name), dds_name);
  EXPECT_EQ(mav::introspection::has_key(*s), Msg::isKeyDefined());
  Msg msg;
  const Bytes bytes = serialize<PubSub>(msg);
  const auto sample = decode_sample(bytes, *s);
  EXPECT_EQ(sample.body_bytes_used + 4, bytes.size());
}

}  // namespace

TEST(Introspection, EveryGeneratedTypeIsFoundKeyedAndDecodes) {
  const SchemaSet schemas = SchemaSet::from_embedded();
  check_generated_type<builtin_interfaces::msg::TimePubSubType, builtin_interfaces::msg::Time>(schemas);
  check_generated_type<std_msgs::msg::HeaderPubSubType, std_msgs::msg::Header>(schemas);
  check_generated_type<geometry_msgs::msg::PointPubSubType, geometry_msgs::msg::Point>(schemas);
  check_generated_type<geometry_msgs::msg::Vector3PubSubType, geometry_msgs::msg::Vector3>(schemas);
  check_generated_type<geometry_msgs::msg::QuaternionPubSubType, geometry_msgs::msg::Quaternion>(schemas);
  check_generated_type<geometry_msgs::msg::PosePubSubType, geometry_msgs::msg::Pose>(schemas);
  check_generated_type<geometry_msgs::msg::PoseStampedPubSubType, geometry_msgs::msg::PoseStamped>(schemas);
  check_generated_type<geometry_msgs::msg::PoseWithCovariancePubSubType, geometry_msgs::msg::PoseWithCovariance>(
      schemas);
  check_generated_type<geometry_msgs::msg::TwistPubSubType, geometry_msgs::msg::Twist>(schemas);
  check_generated_type<geometry_msgs::msg::TwistWithCovariancePubSubType, geometry_msgs::msg::TwistWithCovariance>(
      schemas);
  check_generated_type<mav::msg::AttitudeCommandPubSubType, mav::msg::AttitudeCommand>(schemas);
  check_generated_type<mav::msg::WindEstimatePubSubType, mav::msg::WindEstimate>(schemas);
  check_generated_type<mav::core::HeaderPubSubType, mav::core::Header>(schemas);
  check_generated_type<mav::msg::OccupancyMapPubSubType, mav::msg::OccupancyMap>(schemas);
  check_generated_type<mav::msg::VoPosePubSubType, mav::msg::VoPose>(schemas);
  check_generated_type<mav::msg::DepthMapPubSubType, mav::msg::DepthMap>(schemas);
  check_generated_type<mav::msg::TrajectoryPointPubSubType, mav::msg::TrajectoryPoint>(schemas);
  check_generated_type<mav::msg::TrajectoryPubSubType, mav::msg::Trajectory>(schemas);
  check_generated_type<mav::msg::GroundTruthPubSubType, mav::msg::GroundTruth>(schemas);
  check_generated_type<mav::msg::CollisionEventPubSubType, mav::msg::CollisionEvent>(schemas);
  check_generated_type<mav::msg::VehicleStatePubSubType, mav::msg::VehicleState>(schemas);
  check_generated_type<mav::msg::CounterPubSubType, mav::msg::Counter>(schemas);
  check_generated_type<mav::msg::HeartbeatPubSubType, mav::msg::Heartbeat>(schemas);
  check_generated_type<nav_msgs::msg::OdometryPubSubType, nav_msgs::msg::Odometry>(schemas);
  check_generated_type<nav_msgs::msg::PathPubSubType, nav_msgs::msg::Path>(schemas);
  check_generated_type<rosgraph_msgs::msg::ClockPubSubType, rosgraph_msgs::msg::Clock>(schemas);
  check_generated_type<sensor_msgs::msg::ImagePubSubType, sensor_msgs::msg::Image>(schemas);
  check_generated_type<sensor_msgs::msg::CompressedImagePubSubType, sensor_msgs::msg::CompressedImage>(schemas);
  check_generated_type<sensor_msgs::msg::RegionOfInterestPubSubType, sensor_msgs::msg::RegionOfInterest>(schemas);
  check_generated_type<sensor_msgs::msg::CameraInfoPubSubType, sensor_msgs::msg::CameraInfo>(schemas);
  check_generated_type<sensor_msgs::msg::ImuPubSubType, sensor_msgs::msg::Imu>(schemas);
  check_generated_type<sensor_msgs::msg::RangePubSubType, sensor_msgs::msg::Range>(schemas);
}

TEST(Introspection, LookupByIdlDdsAndRos2Names) {
  const SchemaSet schemas = SchemaSet::from_embedded();
  const auto* image = schemas.find_struct("sensor_msgs::msg::Image");
  ASSERT_NE(image, nullptr);
  EXPECT_EQ(schemas.find_struct("sensor_msgs::msg::dds_::Image_"), image);
  EXPECT_EQ(schemas.find_struct(sensor_msgs::msg::ImagePubSubType().getName()), image);
  EXPECT_EQ(schemas.find_struct("sensor_msgs/msg/Image"), image);
  EXPECT_EQ(schemas.find_struct("::sensor_msgs::msg::Image"), image);
  EXPECT_EQ(schemas.find_struct("sensor_msgs::msg::Imagee"), nullptr);
  EXPECT_EQ(schemas.find_struct("sensor_msgs::msg::dds_::Imagee_"), nullptr);
  EXPECT_EQ(image->file, "sensor_msgs.idl");
  EXPECT_NE(schemas.find_enum("mav::msg::ComponentState"), nullptr);
  try {
    schemas.get_struct("nope::Missing");
    ADD_FAILURE() << "no exception";
  } catch (const std::out_of_range& e) {
    EXPECT_NE(std::string(e.what()).find("nope::Missing"), std::string::npos);
  }
}

TEST(Introspection, HasKey) {
  const SchemaSet schemas = SchemaSet::from_embedded();
  EXPECT_TRUE(schemas.has_key("mav::msg::Heartbeat"));
  EXPECT_TRUE(schemas.has_key("mav::msg::dds_::Heartbeat_"));
  EXPECT_FALSE(schemas.has_key("sensor_msgs::msg::Image"));
  EXPECT_FALSE(schemas.has_key("mav::core::Header"));
  const auto& hb = schemas.get_struct("mav::msg::Heartbeat");
  std::vector<std::string> keys;
  for (const auto& m : hb.members) {
    if (m.is_key) keys.push_back(m.name);
  }
  EXPECT_EQ(keys, (std::vector<std::string>{"vehicle_id", "component_name"}));
}

TEST(Introspection, IdlTextForListsDependencyFilesFirstAndReparses) {
  const SchemaSet schemas = SchemaSet::from_embedded();
  const auto& path = schemas.get_struct("nav_msgs::msg::Path");
  EXPECT_EQ(schemas.files_for(path), (std::vector<std::string>{"builtin_interfaces.idl", "std_msgs.idl",
                                                                "geometry_msgs.idl", "nav_msgs.idl"}));
  EXPECT_EQ(schemas.files_for(schemas.get_struct("mav::msg::Heartbeat")),
            (std::vector<std::string>{"mav_core.idl", "mav_system.idl"}));
  EXPECT_EQ(schemas.files_for(schemas.get_struct("builtin_interfaces::msg::Time")),
            (std::vector<std::string>{"builtin_interfaces.idl"}));

  // The concatenation is a self-contained schema for the type.
  const std::string text = schemas.idl_text_for(path);
  const SchemaSet alone = SchemaSet::from_sources({{"Path.idl", text}});
  ASSERT_NE(alone.find_struct("nav_msgs::msg::Path"), nullptr);
  nav_msgs::msg::Path msg;
  msg.poses().resize(1);
  msg.poses()[0].pose().position().x(4.5);
  const Value v = decode_cdr(serialize<nav_msgs::msg::PathPubSubType>(msg), alone.get_struct("nav_msgs::msg::Path"));
  EXPECT_EQ(v["poses"][0].at_path("pose.position.x").as_double(), 4.5);
}

// --- Malformed input: bytes come from the network. ---

TEST(Introspection, EveryTruncationThrowsCdrError) {
  const SchemaSet schemas = SchemaSet::from_embedded();
  mav::msg::Heartbeat hb = test_heartbeat();
  const Bytes bytes = serialize<mav::msg::HeartbeatPubSubType>(hb);
  const auto& type = schemas.get_struct("mav::msg::Heartbeat");
  for (std::size_t n = 0; n < bytes.size(); ++n) {
    const Bytes cut(bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(n));
    EXPECT_THROW(decode_cdr(cut, type), CdrError) << "prefix of " << n << " bytes";
  }
  sensor_msgs::msg::Image img = test_image();
  const Bytes image = serialize<sensor_msgs::msg::ImagePubSubType>(img);
  const auto& image_type = schemas.get_struct("sensor_msgs::msg::Image");
  for (std::size_t n : {std::size_t{0}, std::size_t{3}, std::size_t{4}, std::size_t{20}, std::size_t{40},
                        image.size() / 2, image.size() - 1}) {
    EXPECT_THROW(decode_cdr(std::span(image.data(), n), image_type), CdrError) << n;
  }
}

TEST(Introspection, TruncationErrorNamesFieldAndOffset) {
  const SchemaSet schemas = SchemaSet::from_embedded();
  mav::msg::Heartbeat hb = test_heartbeat();
  const Bytes bytes = serialize<mav::msg::HeartbeatPubSubType>(hb);
  try {
    decode_cdr(std::span(bytes.data(), bytes.size() - 1), schemas.get_struct("mav::msg::Heartbeat"));
    FAIL() << "no exception";
  } catch (const CdrError& e) {
    EXPECT_EQ(e.field_path(), "counters[2].value");
    const std::string what = e.what();
    EXPECT_EQ(what.find("mav::msg::Heartbeat: counters[2].value: truncated"), 0u) << what;
    EXPECT_NE(what.find("offset"), std::string::npos);
  }
}

TEST(Introspection, HugeCountsAreRefusedBeforeAllocating) {
  const SchemaSet schemas = SchemaSet::from_embedded();
  sensor_msgs::msg::Image img;
  img.data({1, 2, 3});
  Bytes bytes = serialize<sensor_msgs::msg::ImagePubSubType>(img);
  // The data count is the 4 bytes before the last 3; a corrupt count of 4e9 must not allocate.
  for (int i = 0; i < 4; ++i) bytes[bytes.size() - 4 - static_cast<std::size_t>(i)] = 0xff;
  EXPECT_THROW(decode_cdr(bytes, schemas.get_struct("sensor_msgs::msg::Image")), CdrError);

  mav::msg::Heartbeat hb = test_heartbeat();
  Bytes hb_bytes = serialize<mav::msg::HeartbeatPubSubType>(hb);
  hb_bytes[7] = 0xff;  // top byte of the vehicle_id length (body offset 0): a ~4 GB string
  EXPECT_THROW(decode_cdr(hb_bytes, schemas.get_struct("mav::msg::Heartbeat")), CdrError);
}

TEST(Introspection, RandomCorruptionThrowsOrDecodesButNeverCrashes) {
  const SchemaSet schemas = SchemaSet::from_embedded();
  std::mt19937 rng(1234);
  auto fuzz = [&](const Bytes& original, const mav::introspection::StructType& type) {
    for (int round = 0; round < 3000; ++round) {
      Bytes b = original;
      const int flips = 1 + static_cast<int>(rng() % 4);
      for (int f = 0; f < flips; ++f) b[4 + rng() % (b.size() - 4)] = static_cast<std::uint8_t>(rng());
      if (rng() % 3 == 0) b.resize(4 + rng() % (b.size() - 4));
      try {
        const Value v = decode_cdr(b, type);
        (void)mav::introspection::to_text(v);
        (void)mav::introspection::to_json(v, 16).dump();
      } catch (const CdrError&) {
      }
    }
  };
  mav::msg::Heartbeat hb = test_heartbeat();
  fuzz(serialize<mav::msg::HeartbeatPubSubType>(hb), schemas.get_struct("mav::msg::Heartbeat"));
  nav_msgs::msg::Path path;
  path.poses().resize(3);
  fuzz(serialize<nav_msgs::msg::PathPubSubType>(path), schemas.get_struct("nav_msgs::msg::Path"));
}

TEST(Introspection, UnsupportedEncapsulationIsNamed) {
  const SchemaSet schemas = SchemaSet::from_embedded();
  builtin_interfaces::msg::Time t;
  Bytes bytes = serialize<builtin_interfaces::msg::TimePubSubType>(t);
  bytes[1] = 0x07;  // PLAIN_CDR2 little endian
  try {
    decode_cdr(bytes, schemas.get_struct("builtin_interfaces::msg::Time"));
    FAIL() << "no exception";
  } catch (const CdrError& e) {
    EXPECT_NE(std::string(e.what()).find("0x0007"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("XCDR2"), std::string::npos) << e.what();
  }
}

// --- Types outside the project's IDL, serialized with fastcdr directly. ---

namespace {

// A CDR little-endian payload written by `fill`, with the DDS encapsulation header.
template <class Fill>
Bytes cdr_payload(Fill fill) {
  std::vector<char> buffer(4096);
  eprosima::fastcdr::FastBuffer fast(buffer.data(), buffer.size());
  eprosima::fastcdr::Cdr cdr(fast, eprosima::fastcdr::Cdr::LITTLE_ENDIANNESS, eprosima::fastcdr::Cdr::DDS_CDR);
  cdr.serialize_encapsulation();
  fill(cdr);
  return Bytes(buffer.begin(), buffer.begin() + static_cast<std::ptrdiff_t>(cdr.getSerializedDataLength()));
}

}  // namespace

TEST(Introspection, AllPrimitivesAlignmentAndMultiDimensionalArrays) {
  const SchemaSet schemas = SchemaSet::from_sources({{"t.idl", R"(
    module t {
      enum Color { RED, GREEN, @value(7) BLUE };
      struct Inner { char c; int16 s; };
      struct All {
        boolean b; octet o; char c; int8 i8; uint8 u8; short i16; unsigned short u16;
        long i32; unsigned long u32; long long i64; unsigned long long u64; float f; double d;
        string<8> name;
        sequence<double> empty;      // empty: fastcdr does not align it
        uint32 after_empty;
        sequence<int16, 4> bounded;
        double m[2][3];
        Inner grid[2][2];
        Color colors[3];
        sequence<string> words;
        sequence<sequence<int32>> nested;
      };
    };
  )"}});
  const Bytes bytes = cdr_payload([](eprosima::fastcdr::Cdr& c) {
    c << true << static_cast<std::uint8_t>(200) << 'x' << static_cast<std::int8_t>(-5)
      << static_cast<std::uint8_t>(250) << static_cast<std::int16_t>(-300) << static_cast<std::uint16_t>(60000)
      << static_cast<std::int32_t>(-70000) << static_cast<std::uint32_t>(4000000000u)
      << static_cast<std::int64_t>(-5000000000LL) << static_cast<std::uint64_t>(18000000000000000000ULL) << 1.5f
      << -2.25;
    c << std::string("abc");
    c << std::vector<double>{};
    c << static_cast<std::uint32_t>(77);
    c << std::vector<std::int16_t>{1, -2, 3};
    const std::array<std::array<double, 3>, 2> m{{{1, 2, 3}, {4, 5, 6}}};
    c << m;
    for (int i = 0; i < 4; ++i) c << static_cast<char>('a' + i) << static_cast<std::int16_t>(i * 10);
    c << static_cast<std::uint32_t>(7) << static_cast<std::uint32_t>(1) << static_cast<std::uint32_t>(9);
    c << std::vector<std::string>{"one", "", "three"};
    c << std::vector<std::vector<std::int32_t>>{{1, 2}, {}, {3}};
  });
  const auto sample = decode_sample(bytes, schemas.get_struct("t::All"));
  EXPECT_EQ(sample.trailing_bytes, 0u);
  const Value& v = sample.value;
  EXPECT_TRUE(v["b"].as_bool());
  EXPECT_EQ(v["o"].as_uint(), 200u);
  EXPECT_EQ(v["c"].as_int(), 'x');
  EXPECT_EQ(v["i8"].as_int(), -5);
  EXPECT_EQ(v["u8"].as_uint(), 250u);
  EXPECT_EQ(v["i16"].as_int(), -300);
  EXPECT_EQ(v["u16"].as_uint(), 60000u);
  EXPECT_EQ(v["i32"].as_int(), -70000);
  EXPECT_EQ(v["u32"].as_uint(), 4000000000u);
  EXPECT_EQ(v["i64"].as_int(), -5000000000LL);
  EXPECT_EQ(v["u64"].as_uint(), 18000000000000000000ULL);
  EXPECT_EQ(v["f"].as_double(), 1.5);
  EXPECT_EQ(v["d"].as_double(), -2.25);
  EXPECT_EQ(v["name"].as_string(), "abc");
  EXPECT_EQ(v["empty"].size(), 0u);
  EXPECT_EQ(v["after_empty"].as_uint(), 77u);
  EXPECT_EQ(as_vector<std::int16_t>(v["bounded"]), (std::vector<std::int16_t>{1, -2, 3}));
  ASSERT_EQ(v["m"].size(), 2u);
  EXPECT_EQ(v["m"].element_type(), "double[3]");
  EXPECT_EQ(as_vector<double>(v["m"][1]), (std::vector<double>{4, 5, 6}));
  EXPECT_EQ(v["grid"][1][0]["c"].as_int(), 'c');
  EXPECT_EQ(v["grid"][1][1]["s"].as_int(), 30);
  EXPECT_EQ(v["colors"][0].enumerator(), "BLUE");
  EXPECT_EQ(v["colors"][0].enum_value(), 7u);
  EXPECT_EQ(v["colors"][1].enumerator(), "GREEN");
  EXPECT_EQ(v["colors"][2].enumerator(), "");  // 9 is not an enumerator: kept as a number
  EXPECT_EQ(v["colors"][2].enum_value(), 9u);
  ASSERT_EQ(v["words"].size(), 3u);
  EXPECT_EQ(v["words"][2].as_string(), "three");
  EXPECT_EQ(v["words"][1].as_string(), "");
  EXPECT_EQ(v["nested"].element_type(), "sequence<int32>");
  EXPECT_EQ(as_vector<std::int32_t>(v["nested"][0]), (std::vector<std::int32_t>{1, 2}));
  EXPECT_EQ(v["nested"][1].size(), 0u);
}

TEST(Introspection, BoundsAreEnforced) {
  const SchemaSet schemas = SchemaSet::from_sources(
      {{"b.idl", "module b { struct S { string<3> s; }; struct Q { sequence<octet, 2> q; }; };"}});
  const Bytes long_string = cdr_payload([](eprosima::fastcdr::Cdr& c) { c << std::string("abcd"); });
  EXPECT_THROW(decode_cdr(long_string, schemas.get_struct("b::S")), CdrError);
  const Bytes ok_string = cdr_payload([](eprosima::fastcdr::Cdr& c) { c << std::string("abc"); });
  EXPECT_EQ(decode_cdr(ok_string, schemas.get_struct("b::S"))["s"].as_string(), "abc");
  const Bytes long_seq = cdr_payload([](eprosima::fastcdr::Cdr& c) { c << std::vector<std::uint8_t>{1, 2, 3}; });
  EXPECT_THROW(decode_cdr(long_seq, schemas.get_struct("b::Q")), CdrError);
}

TEST(Introspection, RecursionThroughSequencesIsDepthLimited) {
  const SchemaSet schemas =
      SchemaSet::from_sources({{"r.idl", "module r { struct Node; struct Node { sequence<r::Node> children; }; };"}});
  // Each level: count 1, then the child. 200 levels deep, then an empty leaf.
  const Bytes deep = cdr_payload([](eprosima::fastcdr::Cdr& c) {
    for (int i = 0; i < 200; ++i) c << static_cast<std::uint32_t>(1);
    c << static_cast<std::uint32_t>(0);
  });
  EXPECT_THROW(decode_cdr(deep, schemas.get_struct("r::Node")), CdrError);
  mav::introspection::DecodeOptions options;
  options.max_depth = 1000;
  const Value v = decode_cdr(deep, schemas.get_struct("r::Node"), options);
  EXPECT_EQ(v["children"][0]["children"].size(), 1u);
}
