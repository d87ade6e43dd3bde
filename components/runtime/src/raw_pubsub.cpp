#include "mav_runtime/raw_pubsub.hpp"

#include <cstring>

#include "raw_type.hpp"

namespace mav::runtime {

namespace {

/// The raw type of a writer: a keyed topic's samples need an instance handle, and the bytes'
/// key is not looked at; every sample is one instance (one vehicle's stream), whose handle must
/// be defined (non-zero) for Fast DDS to accept the write.
class RawWriterType final : public RawBytesType {
 public:
  using RawBytesType::RawBytesType;
  bool getKey(void*, eprosima::fastrtps::rtps::InstanceHandle_t* handle, bool) override {
    std::memset(handle->value, 0, sizeof(handle->value));
    handle->value[15] = 1;
    return true;
  }
};

}  // namespace

struct RawPublisher::Impl {
  std::shared_ptr<detail::WriterCore> writer;
  RawBytes scratch;
};

RawPublisher::RawPublisher(Participant& participant, const std::string& type_name, bool keyed,
                           const std::string& topic, const std::string& profile)
    : impl_(std::make_unique<Impl>()) {
  impl_->writer = participant.create_writer(std::make_unique<RawWriterType>(type_name, keyed), topic, profile);
}

RawPublisher::~RawPublisher() = default;
RawPublisher::RawPublisher(RawPublisher&&) noexcept = default;
RawPublisher& RawPublisher::operator=(RawPublisher&&) noexcept = default;

bool RawPublisher::publish(std::span<const std::uint8_t> cdr) {
  // The writer counts a refusal in "<topic>.refused" (the raw type refuses fewer than 4 bytes).
  impl_->scratch.bytes.assign(cdr.begin(), cdr.end());
  return impl_->writer->write(&impl_->scratch);
}

std::size_t RawPublisher::matched_readers() const { return impl_->writer->matched_readers(); }
const std::string& RawPublisher::topic() const { return impl_->writer->topic(); }

}  // namespace mav::runtime
