// absurd_sample: every type of the project's IDL, every class of absurdity, decodes as its type
// (type-correct on the wire), with the values of its class; the generated code reads it too.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "mav_introspection/absurd_sample.hpp"
#include "mav_introspection/cdr_decoder.hpp"
#include "mav_introspection/idl_schema.hpp"
#include "mav_statePubSubTypes.h"

namespace {

using namespace mav::introspection;

/// Calls `f(name, value)` for every primitive leaf of the tree, `name` the member's own name.
template <class F>
void for_each_leaf(const Value& v, const std::string& name, F&& f) {
  if (v.is_struct()) {
    for (const auto& field : v.fields()) for_each_leaf(field.value, field.name, f);
  } else if (v.kind() == Value::Kind::Array) {
    for (const auto& item : v.elements()) for_each_leaf(item, name, f);
  } else if (v.kind() == Value::Kind::Primitive) {
    f(name, v);
  }
}

constexpr std::int64_t kFarNs = 3'155'760'000'000'000'000LL;

TEST(AbsurdSample, EveryTypeAndClassDecodesAsItsTypeWithTheClassesValues) {
  const SchemaSet schemas = SchemaSet::from_embedded();
  std::mt19937_64 rng(7);
  std::size_t samples = 0;
  for (const std::string& name : schemas.struct_names()) {
    const StructType& type = schemas.get_struct(name);
    for (int k = 0; k < kAbsurdityCount; ++k) {
      const auto a = static_cast<Absurdity>(k);
      const std::vector<std::uint8_t> cdr = absurd_sample(type, a, rng);
      DecodedSample d;
      ASSERT_NO_THROW(d = decode_sample(cdr, type)) << name << ", " << absurdity_name(a);
      EXPECT_EQ(d.trailing_bytes, 0u) << name;
      ++samples;
      for_each_leaf(d.value, "", [&](const std::string& leaf, const Value& v) {
        if (leaf == "t_ns") EXPECT_EQ(std::llabs(v.as_int()), kFarNs) << name << "." << leaf;
        if (a == Absurdity::kNonFinite && (leaf == "x" || leaf == "y" || leaf == "z")) {
          EXPECT_FALSE(std::isfinite(v.as_double())) << name << "." << leaf;
        }
      });
    }
  }
  EXPECT_GT(samples, 100u);
}

TEST(AbsurdSample, TheGeneratedCodeReadsItAndSeesTheAbsurdValues) {
  const SchemaSet schemas = SchemaSet::from_embedded();
  const StructType& type = schemas.get_struct("mav::msg::VehicleState");
  std::mt19937_64 rng(11);
  AbsurdSampleOptions o;
  o.vehicle_id = "mav1";
  for (const Absurdity a : {Absurdity::kNonFinite, Absurdity::kHuge, Absurdity::kFarStamps}) {
    std::vector<std::uint8_t> cdr = absurd_sample(type, a, rng, o);
    eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(cdr.size()));
    std::copy(cdr.begin(), cdr.end(), payload.data);
    payload.length = static_cast<std::uint32_t>(cdr.size());
    mav::msg::VehicleStatePubSubType generated;
    mav::msg::VehicleState s;
    ASSERT_TRUE(generated.deserialize(&payload, &s)) << absurdity_name(a);
    EXPECT_EQ(std::llabs(s.header().t_ns()), kFarNs);
    if (a == Absurdity::kNonFinite) EXPECT_TRUE(std::isnan(s.pos_w_m()[0]) || std::isinf(s.pos_w_m()[0]));
    if (a == Absurdity::kHuge) EXPECT_GE(std::abs(s.pos_w_m()[0]), 1e299);
    if (a != Absurdity::kHuge) EXPECT_EQ(s.vehicle_id(), "mav1");
  }
}

TEST(AbsurdSample, GarbageIsAtLeastAHeaderLongAndSeededTheSameTwice) {
  std::mt19937_64 a(3), b(3);
  for (int i = 0; i < 50; ++i) {
    const auto x = garbage_bytes(a, 300), y = garbage_bytes(b, 300);
    EXPECT_EQ(x, y);
    EXPECT_GE(x.size(), 4u);
    EXPECT_LE(x.size(), 300u);
  }
}

}  // namespace
