#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <thread>

#include <fastcdr/exceptions/BadParamException.h>

#include "../src/guarded_type.hpp"
#include "mav_controlPubSubTypes.h"
#include "mav_runtime/cdr_guard.hpp"
#include "mav_runtime/clock.hpp"
#include "mav_runtime/counters.hpp"
#include "mav_runtime/log.hpp"
#include "mav_runtime/topics.hpp"
#include "mav_runtime/transport.hpp"

using namespace mav::runtime;

TEST(Topics, NamesAreNamespacedUnderRt) {
  EXPECT_EQ(topic_name("mav1", Stream::kImu), "rt/mav1/imu");
  EXPECT_EQ(topic_name("mav1", Stream::kFrontCompressed), "rt/mav1/camera/front/image_raw/compressed");
  EXPECT_EQ(topic_name("mav1", Stream::kClock), "rt/clock");
  EXPECT_EQ(ros_topic_name("rt/mav1/imu"), "/mav1/imu");
}

TEST(Topics, TableIsCompleteAndUnique) {
  const auto& table = stream_table();
  for (std::size_t i = 0; i < table.size(); ++i) {
    EXPECT_EQ(static_cast<std::size_t>(table[i].stream), i) << table[i].suffix;
    for (std::size_t j = i + 1; j < table.size(); ++j) EXPECT_NE(table[i].suffix, table[j].suffix);
    EXPECT_NE(table[i].type_name.find("::dds_::"), std::string_view::npos) << table[i].suffix;
  }
}

TEST(Topics, VehicleIdFollowsRosNameRules) {
  EXPECT_TRUE(is_valid_vehicle_id("mav1"));
  EXPECT_TRUE(is_valid_vehicle_id("quad_07"));
  EXPECT_FALSE(is_valid_vehicle_id(""));
  EXPECT_FALSE(is_valid_vehicle_id("1mav"));
  EXPECT_FALSE(is_valid_vehicle_id("mav/1"));
  EXPECT_FALSE(is_valid_vehicle_id("mav-1"));
}

TEST(Transport, ParsesKnownNamesOnly) {
  EXPECT_EQ(parse_transport("udp"), Transport::kUdp);
  EXPECT_EQ(to_string(parse_transport("shm")), "shm");
  EXPECT_THROW(parse_transport("carrier-pigeon"), std::invalid_argument);
  EXPECT_EQ(parse_transport("lossy-udp"), Transport::kLossyUdp);
  for (const auto& name : transport_names()) EXPECT_EQ(to_string(parse_transport(name)), name);
  try {
    parse_transport("ip");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "transport must be one of shm|udp|tcp|lossy-udp|profile, got 'ip'");
  }
}

TEST(SimClock, AdvancesOnlyForwardAndWakesSleepers) {
  SimClock clock;
  EXPECT_TRUE(clock.set_time_ns(100));
  EXPECT_FALSE(clock.set_time_ns(50));
  EXPECT_EQ(clock.now_ns(), 100);
  bool woke = false;
  std::thread sleeper([&] { woke = clock.sleep_until_ns(1000); });
  std::this_thread::sleep_for(std::chrono::milliseconds(10));
  clock.set_time_ns(999);
  clock.set_time_ns(1000);
  sleeper.join();
  EXPECT_TRUE(woke);
  std::thread interrupted([&] { woke = clock.sleep_until_ns(5000); });
  clock.interrupt();
  interrupted.join();
  EXPECT_FALSE(woke);
}

TEST(Counters, StableReferencesAndSnapshotOrder) {
  Counters counters;
  auto& a = counters.get("a");
  auto& b = counters.get("b");
  for (int i = 0; i < 100; ++i) counters.get("c" + std::to_string(i));
  a += 3;
  b += 1;
  EXPECT_EQ(&counters.get("a"), &a);
  const auto snap = counters.snapshot();
  ASSERT_EQ(snap.size(), 102u);
  EXPECT_EQ(snap[0], (std::pair<std::string, std::uint64_t>{"a", 3}));
  EXPECT_EQ(snap[1].second, 1u);
}

TEST(RateLimiter, FirstPassesThenHoldsBack) {
  RateLimiter limiter(std::chrono::hours(1));
  std::uint64_t suppressed = 99;
  EXPECT_TRUE(limiter.allow(&suppressed));
  EXPECT_EQ(suppressed, 0u);
  EXPECT_FALSE(limiter.allow(&suppressed));
  EXPECT_FALSE(limiter.allow(&suppressed));
}

TEST(Log, ParsesLevels) {
  EXPECT_EQ(parse_log_level("warn"), LogLevel::kWarn);
  EXPECT_THROW(parse_log_level("loud"), std::invalid_argument);
}

#include "mav_runtime/validators.hpp"

TEST(Validators, ImageSizeStepAndEncoding) {
  sensor_msgs::msg::Image img;
  img.width(4);
  img.height(2);
  img.step(4);
  img.encoding("mono8");
  img.data().resize(8);
  EXPECT_FALSE(check_image(img));
  img.data().resize(7);
  EXPECT_EQ(*check_image(img), "data has 7 bytes, step * height = 8");
  img.data().resize(8);
  img.encoding("yuv-mystery");
  EXPECT_TRUE(check_image(img));
  img.encoding("rgb8");
  EXPECT_EQ(*check_image(img), "step 4 < width * 3");
}

TEST(Validators, ImuRejectsNanAndImpossibleValues) {
  sensor_msgs::msg::Imu imu;
  imu.linear_acceleration().z(9.81);
  EXPECT_FALSE(check_imu(imu));
  imu.angular_velocity().y(NAN);
  EXPECT_TRUE(check_imu(imu));
  imu.angular_velocity().y(100.0);
  EXPECT_EQ(*check_imu(imu), "angular rate above 35 rad/s");
}

TEST(Validators, RangeKeepsRep117ReadingsAndRefusesBadLimits) {
  sensor_msgs::msg::Range r;
  r.min_range(0.05f);
  r.max_range(40.0f);
  for (const float v : {1.5f, std::nanf(""), INFINITY, -INFINITY}) {
    r.range(v);
    EXPECT_FALSE(check_range(r)) << v;  // a dropout or out-of-range reading is a valid message
  }
  r.max_range(0.01f);
  EXPECT_TRUE(check_range(r));
  r.max_range(NAN);
  EXPECT_TRUE(check_range(r));
}

TEST(Validators, CompressedImageSignature) {
  sensor_msgs::msg::CompressedImage c;
  c.format("jpeg");
  c.data({0xFF, 0xD8, 0xFF, 0xE0});
  EXPECT_FALSE(check_compressed_image(c));
  c.data({0x00, 0x00, 0x00, 0x00});
  EXPECT_TRUE(check_compressed_image(c));
}

// The mapper took a corrupt camera_info's 10841x60278 as the camera's size and dropped every true
// depth map after it (mav fly --garbage): sizes, K's form and the principal point are checked.
TEST(Validators, CameraInfoMustDescribeACameraThatCouldExist) {
  sensor_msgs::msg::CameraInfo info;
  info.width(640);
  info.height(480);
  info.k({400, 0, 319.5, 0, 400, 239.5, 0, 0, 1});
  info.d({0.1, -0.05, 0, 0, 0});
  EXPECT_FALSE(check_camera_info(info));
  auto with = [&](auto change) {
    sensor_msgs::msg::CameraInfo c = info;
    change(c);
    return check_camera_info(c);
  };
  EXPECT_EQ(*with([](auto& c) { c.width(10841); c.height(60278); }), "image size 10841x60278 above 16384 px a side");
  EXPECT_EQ(*with([](auto& c) { c.height(0); }), "empty image size");
  EXPECT_EQ(*with([](auto& c) { c.k()[8] = 0.5; }), "K is not [fx s cx; 0 fy cy; 0 0 1]");
  EXPECT_EQ(*with([](auto& c) { c.k()[3] = 1e-9; }), "K is not [fx s cx; 0 fy cy; 0 0 1]");
  EXPECT_EQ(*with([](auto& c) { c.k()[2] = 700; }), "principal point outside the image");
  EXPECT_EQ(*with([](auto& c) { c.k()[5] = -1; }), "principal point outside the image");
  EXPECT_EQ(*with([](auto& c) { c.k()[4] = -400; }), "focal lengths must be positive");
  EXPECT_TRUE(with([](auto& c) { c.k()[0] = 1e9; }));
  EXPECT_TRUE(with([](auto& c) { c.k()[0] = 4000.5; }));  // fx 10 x fy: no camera
  EXPECT_TRUE(with([](auto& c) { c.d().resize(17); }));
  EXPECT_EQ(*with([](auto& c) { c.k()[1] = NAN; }), "intrinsics are not finite");
  EXPECT_FALSE(with([](auto& c) { c.d().clear(); }));  // no distortion given: a pinhole
}

TEST(Validators, ClockIsWellFormed) {
  rosgraph_msgs::msg::Clock c;
  c.clock().sec(12);
  c.clock().nanosec(999'999'999);
  EXPECT_FALSE(check_clock(c));
  c.clock().nanosec(1'000'000'000);
  EXPECT_EQ(*check_clock(c), "nanosec 1000000000 >= 1e9");
  c.clock().nanosec(0);
  c.clock().sec(-1);
  EXPECT_EQ(*check_clock(c), "negative time");
}

TEST(Validators, NotAheadOfTheReceiversClock) {
  const std::int64_t s = 1'000'000'000;
  EXPECT_FALSE(check_not_ahead(10 * s, 12 * s, 5 * s));  // behind: the caller's order rules apply
  EXPECT_FALSE(check_not_ahead(17 * s, 12 * s, 5 * s));  // exactly the tolerance
  EXPECT_EQ(*check_not_ahead(17 * s + 1'000'000, 12 * s, 5 * s), "stamped 5001 ms ahead of this component's clock");
  // Across the whole int64 range without overflow (a far stamp against a far clock).
  EXPECT_TRUE(check_not_ahead(std::numeric_limits<std::int64_t>::max(), std::numeric_limits<std::int64_t>::min(), 5 * s));
  EXPECT_FALSE(check_not_ahead(std::numeric_limits<std::int64_t>::min(), std::numeric_limits<std::int64_t>::max(), 5 * s));
}

TEST(Validators, StampOrderRejectsStaleAndDuplicate) {
  StampOrder order(1'000'000'000);
  EXPECT_FALSE(order.check(100));
  EXPECT_TRUE(order.check(100));
  EXPECT_TRUE(order.check(50));
  EXPECT_FALSE(order.check(200));
  EXPECT_TRUE(order.check(200 + 2'000'000'000LL));
  EXPECT_EQ(StampOrder::to_ns(2, 5), 2'000'000'005LL);
}

// One stamp decades ahead accepted first (a faulty peer's) does not lock out the good samples
// for ever: 20 refused ones that form a timeline of their own replace it; scattered bad ones
// among them do not (each breaks the run), and a lone bad one later is refused again.
TEST(Validators, StampOrderReanchorsOnARunOfConsistentRefusedStamps) {
  const std::int64_t far = 3'000'000'000'000'000'000LL, ms = 1'000'000;
  StampOrder order(1'000 * ms, 20);
  EXPECT_FALSE(order.check(far));  // the first sample: nothing to compare it with
  for (int i = 1; i < 20; ++i) EXPECT_TRUE(order.check(i * 5 * ms)) << i;
  EXPECT_FALSE(order.check(20 * 5 * ms));  // the 20th of the good timeline: it takes over
  EXPECT_FALSE(order.check(21 * 5 * ms));
  EXPECT_TRUE(order.check(far));           // and the bad stamp is refused now
  EXPECT_FALSE(order.check(22 * 5 * ms));

  StampOrder scattered(1'000 * ms, 3);
  EXPECT_FALSE(scattered.check(1'000 * ms));
  EXPECT_TRUE(scattered.check(10 * ms));
  EXPECT_TRUE(scattered.check(far));  // not a continuation of 10 ms: the run starts again
  EXPECT_TRUE(scattered.check(20 * ms));
  EXPECT_TRUE(scattered.check(30 * ms));
  EXPECT_FALSE(scattered.check(40 * ms));  // three in a row: 20, 30, 40 ms
}

TEST(Validators, StampOrderCanLetTheSameStampThroughTwice) {
  StampOrder order(1'000'000'000, 20, StampOrder::Repeat::kAccept);
  EXPECT_FALSE(order.check(100));
  EXPECT_FALSE(order.check(100));
  EXPECT_TRUE(order.check(99));
  EXPECT_FALSE(order.check(101));
}

// The estimator's stream repeats every 4th stamp (its camera-update state carries the IMU
// state's stamp). Locked out behind a bad stamp, it must still re-anchor: a repeat among the
// refused samples neither extends nor breaks their run (it used to restart it, so the run never
// reached 20 and the controller refused every state until a dropped frame broke the pattern).
TEST(Validators, StampOrderReanchorsOnARefusedStreamThatRepeatsStamps) {
  const std::int64_t far = 3'000'000'000'000'000'000LL, ms = 1'000'000;
  StampOrder order(10'000 * ms, 20, StampOrder::Repeat::kAccept);
  EXPECT_FALSE(order.check(far));
  int refused = 0;
  bool reanchored = false;
  for (int i = 1; i <= 40 && !reanchored; ++i) {
    const std::int64_t t = i * 5 * ms;
    reanchored = !order.check(t);
    refused += !reanchored;
    if (!reanchored && i % 3 == 0) {
      EXPECT_TRUE(order.check(t)) << "a repeat of a refused stamp is refused too";  // the same instant again
      ++refused;
    }
  }
  EXPECT_TRUE(reanchored);
  EXPECT_EQ(refused, 19 + 6);  // 19 distinct stamps and the 6 repeats among them, then the 20th
  EXPECT_FALSE(order.check(41 * 5 * ms));
  EXPECT_TRUE(order.check(far));
}

// The gap between two stamps can exceed INT64_MAX; it is measured without overflow (UBSan found
// the signed subtraction through tests/fuzz/fuzz_validators.cpp).
TEST(Validators, StampOrderJumpAcrossTheWholeRange) {
  StampOrder order;
  EXPECT_FALSE(order.check(std::numeric_limits<std::int64_t>::min() + 1));
  const auto reason = order.check(std::numeric_limits<std::int64_t>::max());
  ASSERT_TRUE(reason);
  EXPECT_NE(reason->find("18446744073709 ms ahead"), std::string::npos) << *reason;
  EXPECT_FALSE(order.check(std::numeric_limits<std::int64_t>::min() + 2));  // the jump was not accepted
}

// A boolean byte other than 0/1 or a header that is not CDR makes the generated deserialize throw
// (fastddsgen 2.3 catches only truncation); on Fast DDS's listener thread that ended the node.
// The runtime's readers drop such a sample instead (found by tests/fuzz/fuzz_cdr.cpp).
TEST(CdrGuard, MalformedPayloadIsRefusedNotThrown) {
  using eprosima::fastrtps::rtps::SerializedPayload_t;
  mav::msg::WindEstimatePubSubType generated;
  GuardedType guarded(std::make_unique<mav::msg::WindEstimatePubSubType>());
  EXPECT_STREQ(guarded.getName(), generated.getName());
  EXPECT_EQ(guarded.m_typeSize, generated.m_typeSize);
  EXPECT_EQ(guarded.m_isGetKeyDefined, generated.m_isGetKeyDefined);

  mav::msg::WindEstimate sent;
  sent.vehicle_id("mav1");
  sent.window_size(7);
  sent.applied(true);
  SerializedPayload_t payload(guarded.getSerializedSizeProvider(&sent)());
  ASSERT_TRUE(guarded.serialize(&sent, &payload));
  mav::msg::WindEstimate got;
  ASSERT_TRUE(guarded.deserialize(&payload, &got));
  EXPECT_TRUE(got == sent);

  payload.data[payload.length - 1] = 2;  // `applied`, the last field: neither false nor true
  EXPECT_THROW(generated.deserialize(&payload, &got), eprosima::fastcdr::exception::BadParamException);
  EXPECT_FALSE(deserialize_guarded(generated, &payload, &got));
  EXPECT_FALSE(guarded.deserialize(&payload, &got));

  payload.data[payload.length - 1] = 1;
  payload.data[0] = 0x7f;  // not a CDR encapsulation
  EXPECT_FALSE(guarded.deserialize(&payload, &got));
  payload.length = 3;  // truncated: refused by the generated code itself
  EXPECT_FALSE(guarded.deserialize(&payload, &got));
}
