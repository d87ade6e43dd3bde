#pragma once
// Publishing serialized samples of any type, for tools that replay what they recorded (mav
// replay): the bytes go onto the wire exactly as given. The subscribing side is
// Participant::create_raw_reader.
#include <cstdint>
#include <memory>
#include <span>
#include <string>

#include "mav_runtime/participant.hpp"

namespace mav::runtime {

class RawPublisher {
 public:
  /// `type_name` is the DDS type name (e.g. "sensor_msgs::msg::dds_::Image_"); `keyed` must
  /// match the subscribers' type or DDS will not match the two. Throws like create_writer.
  RawPublisher(Participant& participant, const std::string& type_name, bool keyed, const std::string& topic,
               const std::string& profile);
  ~RawPublisher();
  RawPublisher(RawPublisher&&) noexcept;
  RawPublisher& operator=(RawPublisher&&) noexcept;

  /// `cdr`: 4-byte encapsulation header + CDR body. False when DDS refused it (too short, or
  /// the writer failed), counted in "<topic>.refused".
  bool publish(std::span<const std::uint8_t> cdr);
  std::size_t matched_readers() const;
  const std::string& topic() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mav::runtime
