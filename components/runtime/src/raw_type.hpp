#pragma once
// A DDS type that carries any sample as its serialized bytes, so tools can subscribe to a topic
// whose C++ type they were not built with (internal to the runtime).
#include <fastdds/dds/topic/TopicDataType.hpp>

#include <cstring>
#include <string>
#include <vector>

namespace mav::runtime {

struct RawBytes {
  std::vector<std::uint8_t> bytes;  // encapsulation header + CDR body
};

class RawBytesType : public eprosima::fastdds::dds::TopicDataType {
 public:
  RawBytesType(const std::string& type_name, bool keyed) {
    setName(type_name.c_str());
    // Large enough for the biggest image; the payload pool grows on demand (PREALLOCATED_WITH_REALLOC).
    m_typeSize = 64 * 1024;
    m_isGetKeyDefined = keyed;
  }

  bool serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* payload) override {
    const auto& raw = *static_cast<const RawBytes*>(data);
    if (raw.bytes.size() < 4) return false;
    if (payload->max_size < raw.bytes.size()) payload->reserve(static_cast<std::uint32_t>(raw.bytes.size()));
    std::memcpy(payload->data, raw.bytes.data(), raw.bytes.size());
    payload->length = static_cast<std::uint32_t>(raw.bytes.size());
    payload->encapsulation = raw.bytes.size() > 1 && raw.bytes[1] == 1 ? CDR_LE : CDR_BE;
    return true;
  }

  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    auto& raw = *static_cast<RawBytes*>(data);
    raw.bytes.assign(payload->data, payload->data + payload->length);
    return true;
  }

  std::function<std::uint32_t()> getSerializedSizeProvider(void* data) override {
    return [data] { return static_cast<std::uint32_t>(static_cast<RawBytes*>(data)->bytes.size()); };
  }

  void* createData() override { return new RawBytes(); }
  void deleteData(void* data) override { delete static_cast<RawBytes*>(data); }

  // The key hash arrives with each sample from keyed writers; tools never need it themselves,
  // and one fixed instance keeps their history bounded.
  bool getKey(void*, eprosima::fastrtps::rtps::InstanceHandle_t* handle, bool) override {
    std::memset(handle->value, 0, sizeof(handle->value));
    return true;
  }
};

}  // namespace mav::runtime
