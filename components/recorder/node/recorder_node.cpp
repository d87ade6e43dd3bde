// mav_recorder: the recorder as a component, so a deploy file can start it on any host (mav fly
// --record puts it on the base station): every selected topic of the domain into an MCAP file
// (topic_recorder.hpp), closed with its summary when the component stops (SIGTERM / SIGINT).
#include <CLI/CLI.hpp>

#include <chrono>
#include <thread>

#include "mav_recorder/recorder_options.hpp"
#include "mav_runtime/component.hpp"
#include "topic_recorder.hpp"

namespace mav::recorder {

namespace {

class RecorderComponent final : public runtime::Component {
 public:
  RecorderComponent(runtime::ComponentContext& ctx, const std::string& out_flag) : ctx_(ctx) {
    RecorderOptions o = ctx.config.is_null() ? RecorderOptions{} : RecorderOptions::from_config(ctx.config);
    if (!out_flag.empty()) o.out_path = out_flag;
    o.validate();
    options_ = o;
  }

  void start() override {
    // A participant of its own: the component's participant already writes the heartbeat topic
    // with its typed writer, and a raw reader of the same topic beside it would not be given
    // the samples; the options (domain, transport, QoS file) are the component's.
    runtime::ParticipantOptions po = ctx_.participant.options();
    po.name = ctx_.instance_name + "_recording";
    recording_participant_ = std::make_unique<runtime::Participant>(po, ctx_.log, ctx_.counters);
    recorder_ = std::make_unique<TopicRecorder>(options_, *recording_participant_);
    recorder_->open();
    ctx_.log.info() << "recording to " << options_.out_path;
    // Discovery and chunk closing on a timer: new topics join within 0.2 s, and the file on
    // disk is never more than one flush period behind.
    ticker_ = std::jthread([this](std::stop_token stop) {
      auto last_flush = std::chrono::steady_clock::now();
      while (!stop.stop_requested()) {
        recorder_->discover();
        const auto now = std::chrono::steady_clock::now();
        if (now - last_flush >= std::chrono::duration<double>(options_.flush_period_s)) {
          recorder_->flush();
          last_flush = now;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(200));
      }
    });
  }

  void stop() override {
    ticker_ = {};
    if (!recorder_) return;
    recorder_->finish();
    ctx_.log.info() << "recorded " << recorder_->summary().dump();
    recorder_.reset();
    recording_participant_.reset();
  }

  runtime::Health health() const override {
    if (!recorder_) return {true, "not recording"};
    return {};
  }

 private:
  runtime::ComponentContext& ctx_;
  RecorderOptions options_;
  std::unique_ptr<runtime::Participant> recording_participant_;
  std::unique_ptr<TopicRecorder> recorder_;  // before the participant in destruction
  std::jthread ticker_;
};

}  // namespace

}  // namespace mav::recorder

int main(int argc, char** argv) {
  auto out = std::make_shared<std::string>();
  mav::runtime::ComponentSpec spec;
  spec.name = "recorder";
  spec.summary = "mav_recorder: every selected topic of the domain into an MCAP file (Foxglove, ros2 bag)";
  spec.add_options = [out](CLI::App& app) { app.add_option("--out", *out, "the MCAP file (instead of the config's out)"); };
  spec.create = [out](mav::runtime::ComponentContext& ctx) -> std::unique_ptr<mav::runtime::Component> {
    return std::make_unique<mav::recorder::RecorderComponent>(ctx, *out);
  };
  return mav::runtime::run_component(argc, argv, spec);
}
