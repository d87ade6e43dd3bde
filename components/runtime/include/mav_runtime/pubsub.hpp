#pragma once
// Typed publish/subscribe over the participant's type-erased endpoints.
//   auto pub = make_publisher<sensor_msgs::msg::ImagePubSubType>(participant, topic, "sensor");
//   pub.publish(image);
//   auto sub = make_subscriber<sensor_msgs::msg::ImuPubSubType>(participant, topic, "sensor",
//       [](const sensor_msgs::msg::Imu& m, const ReceiveInfo&) { ... }, validate_imu);
// A validator returns a reason for a bad sample (NaN, wrong size, stale stamp): the sample is
// dropped, counted as "<topic>.rejected" and logged (rate-limited), and the node keeps running.
#include <chrono>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <thread>

#include "mav_runtime/participant.hpp"

namespace mav::runtime {

namespace detail {

/// Polls `matched()` every 10 ms until it reaches `count`; false on timeout.
template <class Matched>
bool wait_for_matches(const Matched& matched, std::size_t count, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (matched() < count) {
    if (std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return true;
}

}  // namespace detail

template <class PubSubT>
class Publisher {
 public:
  using Message = typename PubSubT::type;

  Publisher() = default;
  explicit Publisher(std::shared_ptr<detail::WriterCore> core) : core_(std::move(core)) {}

  /// False when DDS refused the sample (it is never queued then).
  bool publish(const Message& message) { return core_ && core_->write(&message); }
  std::size_t matched_subscribers() const { return core_ ? core_->matched_readers() : 0; }
  /// Waits until at least `count` readers matched; false on timeout.
  bool wait_for_subscribers(std::size_t count, std::chrono::milliseconds timeout) const {
    return detail::wait_for_matches([this] { return matched_subscribers(); }, count, timeout);
  }
  const std::string& topic() const { return core_->topic(); }
  explicit operator bool() const { return static_cast<bool>(core_); }

 private:
  std::shared_ptr<detail::WriterCore> core_;
};

template <class PubSubT>
class Subscriber {
 public:
  using Message = typename PubSubT::type;
  using Callback = std::function<void(const Message&, const ReceiveInfo&)>;
  using Validator = std::function<std::optional<std::string>(const Message&)>;

  Subscriber() = default;
  explicit Subscriber(std::shared_ptr<detail::ReaderCore> core) : core_(std::move(core)) {}

  std::size_t matched_publishers() const { return core_ ? core_->matched_writers() : 0; }
  bool wait_for_publishers(std::size_t count, std::chrono::milliseconds timeout) const {
    return detail::wait_for_matches([this] { return matched_publishers(); }, count, timeout);
  }
  /// Samples delivered to the callback / dropped by the validator.
  std::uint64_t received() const { return core_ ? core_->received() : 0; }
  std::uint64_t rejected() const { return core_ ? core_->rejected() : 0; }
  explicit operator bool() const { return static_cast<bool>(core_); }
  /// Stops delivery: after reset() returns the callback is not running and will not run again.
  void reset() { core_.reset(); }

 private:
  std::shared_ptr<detail::ReaderCore> core_;
};

template <class PubSubT>
Publisher<PubSubT> make_publisher(Participant& participant, const std::string& topic, const std::string& profile) {
  return Publisher<PubSubT>(participant.create_writer(std::make_unique<PubSubT>(), topic, profile));
}

template <class PubSubT>
Subscriber<PubSubT> make_subscriber(Participant& participant, const std::string& topic, const std::string& profile,
                                    typename Subscriber<PubSubT>::Callback callback,
                                    typename Subscriber<PubSubT>::Validator validator = {}) {
  using Message = typename PubSubT::type;
  detail::ErasedValidator erased_validator;
  if (validator) {
    erased_validator = [v = std::move(validator)](const void* s) { return v(*static_cast<const Message*>(s)); };
  }
  detail::ErasedHandler handler = [cb = std::move(callback)](const void* s, const ReceiveInfo& info) {
    cb(*static_cast<const Message*>(s), info);
  };
  return Subscriber<PubSubT>(participant.create_reader(std::make_unique<PubSubT>(), topic, profile,
                                                        std::move(erased_validator), std::move(handler)));
}

}  // namespace mav::runtime
