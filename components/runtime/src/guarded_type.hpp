#pragma once
// A TopicDataType that forwards to the generated one, except that deserialize() drops a payload
// fastcdr throws on (mav_runtime/cdr_guard.hpp): Fast DDS calls it inside take_next_sample on
// its listener thread, where an exception would end the process. Every type the participant
// registers is wrapped (Participant::Impl::topic_for), writers' types too: serialize and the
// rest go straight through (getKey under a lock, see there), so a writer behaves exactly as with
// the generated type.
#include <fastdds/dds/topic/TopicDataType.hpp>

#include <memory>
#include <mutex>

#include "mav_runtime/cdr_guard.hpp"

namespace mav::runtime {

class GuardedType : public eprosima::fastdds::dds::TopicDataType {
 public:
  explicit GuardedType(std::unique_ptr<eprosima::fastdds::dds::TopicDataType> inner) : inner_(std::move(inner)) {
    setName(inner_->getName());
    m_typeSize = inner_->m_typeSize;
    m_isGetKeyDefined = inner_->m_isGetKeyDefined;
    auto_fill_type_object(inner_->auto_fill_type_object());
    auto_fill_type_information(inner_->auto_fill_type_information());
    if (inner_->type_identifier()) type_identifier(inner_->type_identifier());
    if (inner_->type_object()) type_object(inner_->type_object());
    if (inner_->type_information()) type_information(inner_->type_information());
  }

  bool serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* payload) override {
    return inner_->serialize(data, payload);
  }
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    return deserialize_guarded(*inner_, payload, data);
  }
  std::function<std::uint32_t()> getSerializedSizeProvider(void* data) override {
    return inner_->getSerializedSizeProvider(data);
  }
  void* createData() override { return inner_->createData(); }
  void deleteData(void* data) override { inner_->deleteData(data); }
  /// Serialised: fastddsgen's getKey() serialises the key into a buffer that is a member of the
  /// type object, and Fast DDS 2.9 calls it outside the writer's lock, so two threads writing
  /// one topic (or a receive thread and a writer of the same type) raced on that buffer (found by
  /// ThreadSanitizer in controller_node_test): a torn key is a wrong instance.
  bool getKey(void* data, eprosima::fastrtps::rtps::InstanceHandle_t* handle, bool force_md5) override {
    std::lock_guard<std::mutex> lock(key_mutex_);
    return inner_->getKey(data, handle, force_md5);
  }
  bool is_bounded() const override { return inner_->is_bounded(); }
  bool is_plain() const override { return inner_->is_plain(); }
  bool construct_sample(void* memory) const override { return inner_->construct_sample(memory); }

 private:
  std::unique_ptr<eprosima::fastdds::dds::TopicDataType> inner_;
  std::mutex key_mutex_;
};

}  // namespace mav::runtime
