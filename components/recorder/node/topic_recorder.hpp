#pragma once
// Records topics of a DDS domain into an MCAP file: the CDR bytes exactly as they came off the
// wire. Topics are discovered while recording (call discover() periodically: a component
// started later is recorded from its first sample on). Each topic's schema is its IDL
// ("ros2idl": the IDL files that define the type, dependencies first), named like a ROS 2 type
// ("sensor_msgs/msg/Image"); the channel metadata keeps the DDS topic, type and keyedness so
// mav replay can publish it again.
//
// Threads: DDS callbacks only queue the bytes; one writer thread owns the MCAP writer's data
// path (discover() and flush() take the same lock). Used by `mav record` and by the recorder
// component (mav_recorder) alike.
#include <cstdint>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "mav_recorder/recorder_options.hpp"
#include "mav_runtime/participant.hpp"

namespace mav::recorder {

class TopicRecorder {
 public:
  /// Validates the options; opens nothing yet.
  TopicRecorder(const RecorderOptions& options, runtime::Participant& participant);
  ~TopicRecorder();  // finish() if it was not called
  TopicRecorder(const TopicRecorder&) = delete;
  TopicRecorder& operator=(const TopicRecorder&) = delete;

  /// Creates the file and starts the writer thread (std::system_error naming the file).
  void open();
  /// Subscribes to every selected topic discovery announced that is not recorded yet.
  void discover();
  /// Closes the current chunk, so the file on disk is at most one flush period behind.
  void flush();
  /// Unsubscribes, writes what is queued, then the summary and footer. Idempotent.
  void finish();

  /// file, messages, topics (per-topic counts), dropped, chunks, bytes.
  nlohmann::ordered_json summary() const;
  /// "recording: N messages on K topics, X MB written, D dropped".
  std::string progress_line() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mav::recorder
