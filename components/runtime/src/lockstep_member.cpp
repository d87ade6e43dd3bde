#include <atomic>
#include <condition_variable>
#include <mutex>
#include <thread>

#include "mav_runtime/lockstep.hpp"
#include "mav_runtime/pubsub.hpp"
#include "mav_runtime/topics.hpp"
#include "mav_runtime/validators.hpp"
#include "mav_simPubSubTypes.h"
#include "rosgraph_msgsPubSubTypes.h"

namespace mav::runtime {

namespace {

// Simulated time starts at 0 and a flight lasts hours; a wall-clock stamp (ns since 1970) is
// beyond this from 1973 on.
constexpr std::int64_t kWallClockStampNs = 100'000'000'000'000'000LL;

/// Wakes the announcer when a sample was kept. Shared with the participant's callback, which
/// may outlive the member by a moment on a DDS thread.
struct AckSignal {
  std::mutex mutex;
  std::condition_variable cv;
  bool dirty = false;
  bool stopping = false;

  void notify() {
    {
      std::lock_guard<std::mutex> lock(mutex);
      dirty = true;
    }
    cv.notify_one();
  }
};

std::vector<msg::TopicCount> to_msg(const std::vector<LockstepTopicCount>& counts) {
  std::vector<msg::TopicCount> out;
  for (const LockstepTopicCount& c : counts) {
    msg::TopicCount t;
    t.topic(c.topic);
    t.count(c.count);
    t.matched(c.matched);
    out.push_back(std::move(t));
  }
  return out;
}

}  // namespace

bool lockstep_sample_due(std::int64_t source_t_ns, std::int64_t tick_ns) {
  return source_t_ns <= tick_ns || source_t_ns >= kWallClockStampNs;
}

struct LockstepMember::Impl {
  Participant& participant;
  std::string vehicle_id;
  std::string name;
  std::function<void(std::int64_t)> on_time;
  std::function<void(std::int64_t)> on_tick;
  std::shared_ptr<AckSignal> signal = std::make_shared<AckSignal>();
  Publisher<msg::StepAckPubSubType> acks;
  Subscriber<rosgraph_msgs::msg::ClockPubSubType> clock;
  std::atomic<std::int64_t> last_tick_ns{-1};
  std::mutex publish_mutex;
  std::uint32_t seq = 0;  // guarded by publish_mutex
  std::jthread announcer;

  Impl(Participant& p, std::string v, std::string n, std::function<void(std::int64_t)> time,
       std::function<void(std::int64_t)> tick)
      : participant(p), vehicle_id(std::move(v)), name(std::move(n)), on_time(std::move(time)), on_tick(std::move(tick)) {}

  /// The tick first, then the counts: an ack naming tick t counts everything tick t wrote.
  void publish_ack() {
    std::lock_guard<std::mutex> lock(publish_mutex);
    msg::StepAck ack;
    ack.vehicle_id(vehicle_id);
    ack.component_name(name);
    ack.header().t_ns(last_tick_ns.load());
    ack.header().seq(seq++);
    const LockstepCounts counts = participant.lockstep_counts();
    ack.sent(to_msg(counts.sent));
    ack.received(to_msg(counts.received));
    acks.publish(ack);
  }

  // A tick decades ahead, taken, would end the flight's time for this member: refused (10 s),
  // a repeated tick let through (on_clock).
  StampOrder clock_order{10'000'000'000LL, 20, StampOrder::Repeat::kAccept};

  void on_clock(std::int64_t t_ns) {
    // A repeated tick (the simulator republishes a step nobody finished) is run again: nothing
    // new is due, and the ack goes out once more.
    if (t_ns < last_tick_ns.load()) return;
    if (on_time) on_time(t_ns);
    participant.deliver_lockstep(t_ns);
    if (on_tick) on_tick(t_ns);
    last_tick_ns = t_ns;
    publish_ack();
  }

  /// Acknowledges kept samples at once, and everything every 200 ms (a simulator that starts
  /// later, or an ack lost before the endpoints matched).
  void announce(std::stop_token stop) {
    while (!stop.stop_requested()) {
      {
        std::unique_lock<std::mutex> lock(signal->mutex);
        signal->cv.wait_for(lock, std::chrono::milliseconds(200), [&] { return signal->dirty || signal->stopping; });
        if (signal->stopping) return;
        signal->dirty = false;
      }
      publish_ack();
    }
  }
};

LockstepMember::LockstepMember(Participant& participant, std::string vehicle_id, std::string component_name,
                               std::function<void(std::int64_t)> on_time, std::function<void(std::int64_t)> on_tick)
    : impl_(std::make_unique<Impl>(participant, std::move(vehicle_id), std::move(component_name), std::move(on_time),
                                   std::move(on_tick))) {
  participant.set_lockstep_activity([signal = impl_->signal] { signal->notify(); });
  impl_->acks = make_publisher<msg::StepAckPubSubType>(participant, topic_name(impl_->vehicle_id, Stream::kStepAck),
                                                        "state");
}

LockstepMember::~LockstepMember() { stop(); }

void LockstepMember::start() {
  impl_->clock = make_subscriber<rosgraph_msgs::msg::ClockPubSubType>(
      impl_->participant, topic_name(impl_->vehicle_id, Stream::kClock), "state",
      [this](const rosgraph_msgs::msg::Clock& c, const ReceiveInfo&) {
        impl_->on_clock(StampOrder::to_ns(c.clock().sec(), c.clock().nanosec()));
      },
      [this](const rosgraph_msgs::msg::Clock& c) -> std::optional<std::string> {
        if (auto bad = check_clock(c)) return bad;
        return impl_->clock_order.check(StampOrder::to_ns(c.clock().sec(), c.clock().nanosec()));
      });
  impl_->announcer = std::jthread([this](std::stop_token stop) { impl_->announce(stop); });
}

void LockstepMember::stop() {
  impl_->clock.reset();  // no tick runs after this
  {
    std::lock_guard<std::mutex> lock(impl_->signal->mutex);
    impl_->signal->stopping = true;
  }
  impl_->signal->cv.notify_all();
  impl_->announcer = {};
}

std::int64_t LockstepMember::last_tick_ns() const { return impl_->last_tick_ns.load(); }

std::vector<std::string> lockstep_exempt_topics(const std::string& vehicle_id) {
  return {topic_name(vehicle_id, Stream::kClock), topic_name(vehicle_id, Stream::kStepAck),
          topic_name(vehicle_id, Stream::kHeartbeat)};
}

}  // namespace mav::runtime
