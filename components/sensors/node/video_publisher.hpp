#pragma once
// The front camera's JPEG frames for the video link: one DDS sample per frame (same-host and
// wired readers, recorders) and, with video_fec on, the same frames as erasure-coded shards
// (runtime/sharded_pubsub.hpp) for a base station across a lossy radio. DDS sends a stream only
// to its matched readers, so the form nobody reads costs no link time.
#include <string>

#include "mav_runtime/pubsub.hpp"
#include "mav_runtime/sharded_pubsub.hpp"
#include "sensor_msgsPubSubTypes.h"

namespace mav::sensors {

class VideoPublisher {
 public:
  VideoPublisher() = default;
  VideoPublisher(runtime::Participant& participant, const std::string& topic, bool with_fec,
                 const link_fec::FecOptions& fec)
      : whole_(runtime::make_publisher<sensor_msgs::msg::CompressedImagePubSubType>(participant, topic, "video")) {
    if (with_fec) {
      shards_ = runtime::make_sharded_publisher<sensor_msgs::msg::CompressedImagePubSubType>(participant, topic,
                                                                                            "video_fec", fec);
    }
  }
  void publish(const sensor_msgs::msg::CompressedImage& frame) {
    whole_.publish(frame);
    if (shards_) shards_.publish(frame);
  }
  explicit operator bool() const { return static_cast<bool>(whole_); }

 private:
  runtime::Publisher<sensor_msgs::msg::CompressedImagePubSubType> whole_;
  runtime::ShardedPublisher<sensor_msgs::msg::CompressedImagePubSubType> shards_;
};

}  // namespace mav::sensors
