// Harness: every IDL type deserialised from raw CDR bytes, the way a reader gets a sample off
// the network or out of a recording. The first byte picks the type (its index in
// idl_type_list.hpp), the rest is the serialized payload (4-byte encapsulation header + body).
//
// For the picked type:
//   1. the generated PubSubType::deserialize (fastcdr) must return true or false, or throw
//      fastcdr's BadParamException (a bad encapsulation, a boolean byte that is neither 0 nor 1):
//      the runtime's readers catch that and drop the sample (mav_runtime/cdr_guard.hpp);
//   2. what it accepted must serialize and read back to the same bytes (a stable round trip);
//   3. the IDL-driven decoder of the tools (mav_introspection decode_sample, `mav topic echo`,
//      `mav bag`) must decode the same bytes or throw CdrError, and render them as text and JSON.
#include <fastcdr/exceptions/BadParamException.h>
#include <fastdds/rtps/common/SerializedPayload.h>

#include <cstring>
#include <span>
#include <string>
#include <vector>

#include "fuzz_support.hpp"
#include "idl_type_list.hpp"
#include "mav_introspection/cdr_decoder.hpp"
#include "mav_introspection/idl_schema.hpp"
#include "mav_introspection/json_renderer.hpp"
#include "mav_introspection/text_renderer.hpp"
#include "mav_runtime/cdr_guard.hpp"

namespace {

using eprosima::fastrtps::rtps::SerializedPayload_t;

std::vector<std::uint8_t> serialize(auto& type, void* sample) {
  SerializedPayload_t out(type.getSerializedSizeProvider(sample)());
  if (!type.serialize(sample, &out)) mav::fuzz::finding(std::string(type.getName()) + ": serialize failed");
  return {out.data, out.data + out.length};
}

template <class PubSubT>
void fuzz_generated(const std::uint8_t* data, std::size_t size) {
  using T = typename PubSubT::type;
  PubSubT type;
  SerializedPayload_t payload(static_cast<std::uint32_t>(size));
  if (size > 0) std::memcpy(payload.data, data, size);
  payload.length = static_cast<std::uint32_t>(size);
  T sample;
  // The runtime's readers deserialize through this guard: false for every payload that does
  // not decode, whatever fastcdr throws for it.
  if (!mav::runtime::deserialize_guarded(type, &payload, &sample)) return;

  const std::vector<std::uint8_t> once = serialize(type, &sample);
  SerializedPayload_t again(static_cast<std::uint32_t>(once.size()));
  std::memcpy(again.data, once.data(), once.size());
  again.length = static_cast<std::uint32_t>(once.size());
  T copy;
  if (!mav::runtime::deserialize_guarded(type, &again, &copy))
    mav::fuzz::finding(std::string(type.getName()) + ": its own serialization does not deserialize");
  if (serialize(type, &copy) != once) mav::fuzz::finding(std::string(type.getName()) + ": round trip changed the bytes");
}

struct Case {
  const char* idl_name;
  void (*run)(const std::uint8_t*, std::size_t);
};

const std::vector<Case>& cases() {
  static const std::vector<Case> all = {
#define MAV_FUZZ_CASE(T) {#T, &fuzz_generated<T##PubSubType>},
      MAV_FUZZ_IDL_TYPES(MAV_FUZZ_CASE)
#undef MAV_FUZZ_CASE
  };
  return all;
}

const mav::introspection::SchemaSet& schemas() {
  static const mav::introspection::SchemaSet set = mav::introspection::SchemaSet::from_embedded();
  return set;
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  // Every struct of the IDL must be reachable from the selector byte.
  for (const std::string& name : schemas().struct_names()) {
    bool listed = false;
    for (const Case& c : cases()) listed = listed || name == c.idl_name;
    if (!listed) mav::fuzz::finding("IDL struct " + name + " is missing from tests/fuzz/idl_type_list.hpp");
  }
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  mav::fuzz::Input in{data, size};
  const Case& c = cases()[in.take_byte() % cases().size()];
  c.run(in.data, in.size);

  const mav::introspection::StructType& schema = schemas().get_struct(c.idl_name);
  try {
    const auto decoded = mav::introspection::decode_sample(std::span<const std::uint8_t>(in.data, in.size), schema);
    (void)mav::introspection::to_text(decoded.value);
    (void)mav::introspection::to_json(decoded.value, 4);
    (void)mav::introspection::to_ordered_json(decoded.value);
  } catch (const mav::introspection::CdrError&) {
    // documented refusal
  }
  return 0;
}
