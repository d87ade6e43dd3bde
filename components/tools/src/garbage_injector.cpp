#include "garbage_injector.hpp"

#include <chrono>
#include <cmath>
#include <mutex>
#include <random>
#include <stdexcept>
#include <vector>

#include "mav_introspection/absurd_sample.hpp"
#include "mav_introspection/idl_schema.hpp"
#include "mav_runtime/raw_pubsub.hpp"
#include "mav_runtime/topics.hpp"

namespace mav::tools {

GarbageOptions parse_garbage_spec(const std::string& spec) {
  GarbageOptions o;
  const auto at = spec.find('@');
  const auto number = [&](const std::string& text, const char* what) {
    std::size_t used = 0;
    double v = 0.0;
    try {
      v = std::stod(text, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != text.size() || !std::isfinite(v)) {
      throw std::invalid_argument("--garbage '" + spec + "': " + what + " '" + text + "' is not a number (RATE_HZ[@START_S])");
    }
    return v;
  };
  o.rate_hz = number(spec.substr(0, at), "rate");
  if (o.rate_hz <= 0.0 || o.rate_hz > 1000.0) {
    throw std::invalid_argument("--garbage '" + spec + "': rate must be in (0, 1000] samples per second per topic");
  }
  if (at != std::string::npos) {
    o.start_sim_s = number(spec.substr(at + 1), "start");
    if (o.start_sim_s < 0.0 || o.start_sim_s > 3600.0) {
      throw std::invalid_argument("--garbage '" + spec + "': start must be in [0, 3600] simulated seconds");
    }
  }
  return o;
}

struct GarbageInjector::Impl {
  struct Target {
    std::string topic;
    const introspection::StructType* type = nullptr;
    runtime::RawPublisher publisher;
    std::atomic<std::uint64_t> sent{0}, garbage{0}, absurd{0};
  };
  GarbageOptions options;
  std::string vehicle_id;
  introspection::SchemaSet schemas = introspection::SchemaSet::from_embedded();
  std::vector<std::unique_ptr<Target>> targets;

  void run(std::stop_token stop) {
    std::mt19937_64 rng(options.seed);
    introspection::AbsurdSampleOptions absurd;
    absurd.vehicle_id = vehicle_id;
    const auto period = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
        std::chrono::duration<double>(1.0 / options.rate_hz));
    auto next = std::chrono::steady_clock::now();
    std::uint64_t tick = 0;
    while (!stop.stop_requested()) {
      for (auto& t : targets) {
        // Every other sample raw garbage; the rest cycle through the classes of absurdity.
        const bool raw = tick % 2 == 0;
        const std::vector<std::uint8_t> bytes =
            raw ? introspection::garbage_bytes(rng, 512)
                : introspection::absurd_sample(
                      *t->type, static_cast<introspection::Absurdity>((tick / 2) % introspection::kAbsurdityCount), rng,
                      absurd);
        if (t->publisher.publish(bytes)) {
          ++t->sent;
          ++(raw ? t->garbage : t->absurd);
        }
      }
      ++tick;
      next += period;
      const auto now = std::chrono::steady_clock::now();
      if (next < now) next = now;  // behind (a loaded machine): no burst to catch up
      std::this_thread::sleep_until(next);
    }
  }
};

GarbageInjector::GarbageInjector(runtime::Participant& participant, const std::string& vehicle_id, GarbageOptions options)
    : impl_(std::make_unique<Impl>()) {
  impl_->options = options;
  impl_->vehicle_id = vehicle_id;
  for (const runtime::StreamInfo& s : runtime::stream_table()) {
    const introspection::StructType* type = impl_->schemas.find_struct(s.type_name);
    if (type == nullptr) throw std::logic_error("garbage: no IDL for the type " + std::string(s.type_name));
    const std::string topic = runtime::topic_name(vehicle_id, s.stream);
    // The "garbage" profile offers what every reader asks for (config/qos/profiles.xml).
    auto target = std::unique_ptr<Impl::Target>(new Impl::Target{
        topic, type, runtime::RawPublisher(participant, std::string(s.type_name), introspection::has_key(*type), topic, "garbage")});
    impl_->targets.push_back(std::move(target));
  }
}

GarbageInjector::~GarbageInjector() { stop(); }

void GarbageInjector::start() {
  if (thread_.joinable()) return;
  thread_ = std::jthread([this](std::stop_token stop) { impl_->run(stop); });
}

void GarbageInjector::stop() {
  if (!thread_.joinable()) return;
  thread_.request_stop();
  thread_.join();
}

nlohmann::ordered_json GarbageInjector::summary() const {
  nlohmann::ordered_json per_topic = nlohmann::ordered_json::object();
  std::uint64_t sent = 0, garbage = 0, absurd = 0;
  for (const auto& t : impl_->targets) {
    per_topic[t->topic] = t->sent.load();
    sent += t->sent;
    garbage += t->garbage;
    absurd += t->absurd;
  }
  return {{"rate_hz", impl_->options.rate_hz}, {"start_sim_s", impl_->options.start_sim_s},
          {"topics", impl_->targets.size()},   {"sent", sent},
          {"garbage", garbage},                {"absurd", absurd},
          {"per_topic", per_topic}};
}

}  // namespace mav::tools
