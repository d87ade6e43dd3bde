#include "mav_runtime/participant.hpp"

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <fastrtps/xmlparser/XMLProfileManager.h>

#include <algorithm>
#include <deque>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <stdexcept>

#include "guarded_type.hpp"
#include "loopback_transports.hpp"
#include "mav_runtime/link_hosts.hpp"
#include "qos_profiles.hpp"
#include "raw_type.hpp"
#include "security_properties.hpp"

namespace mav::runtime {

namespace dds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

namespace {

std::int64_t to_ns(const eprosima::fastrtps::rtps::Time_t& t) {
  return static_cast<std::int64_t>(t.seconds()) * 1'000'000'000LL + t.nanosec();
}

std::int64_t wall_now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

eprosima::fastrtps::Time_t to_time(std::int64_t t_ns) {
  const std::int64_t sec = t_ns >= 0 ? t_ns / 1'000'000'000LL : -((-t_ns + 999'999'999LL) / 1'000'000'000LL);
  return eprosima::fastrtps::Time_t(static_cast<std::int32_t>(sec), static_cast<std::uint32_t>(t_ns - sec * 1'000'000'000LL));
}

/// Lockstep endpoints may lose nothing while the simulator waits for them: reliable, a history
/// deeper than what one step produces, no lifespan (a wall-clock expiry in simulated time).
template <class Qos>
void make_lockstep_safe(Qos& q) {
  constexpr std::int32_t kDepth = 32;
  q.reliability().kind = dds::RELIABLE_RELIABILITY_QOS;
  if (q.history().kind == dds::KEEP_LAST_HISTORY_QOS) q.history().depth = std::max(q.history().depth, kDepth);
  q.lifespan().duration = eprosima::fastrtps::Duration_t(TIME_T_INFINITE_SECONDS, TIME_T_INFINITE_NANOSECONDS);
  auto& limits = q.resource_limits();
  if (limits.max_samples_per_instance > 0) limits.max_samples_per_instance = std::max(limits.max_samples_per_instance, kDepth);
  if (limits.max_samples > 0) limits.max_samples = std::max(limits.max_samples, limits.max_samples_per_instance);
}

class WriterCoreImpl final : public detail::WriterCore {
 public:
  WriterCoreImpl(dds::Publisher* publisher, dds::DataWriter* writer, std::string topic,
                 std::atomic<std::uint64_t>& sent, std::atomic<std::uint64_t>& refused,
                 const std::function<std::int64_t()>* source_clock)
      : publisher_(publisher), writer_(writer), topic_(std::move(topic)), sent_(sent), refused_(refused),
        source_clock_(source_clock) {}
  ~WriterCoreImpl() override { publisher_->delete_datawriter(writer_); }

  bool write(const void* sample) override {
    bool ok = false;
    if (source_clock_ != nullptr && *source_clock_) {
      ok = writer_->write_w_timestamp(const_cast<void*>(sample), dds::HANDLE_NIL, to_time((*source_clock_)())) ==
           ReturnCode_t::RETCODE_OK;
    } else {
      ok = writer_->write(const_cast<void*>(sample));
    }
    (ok ? sent_ : refused_).fetch_add(1, std::memory_order_relaxed);
    if (ok) written_.fetch_add(1, std::memory_order_relaxed);
    return ok;
  }
  std::size_t matched_readers() const override {
    // get_matched_subscriptions() is not implemented in Fast DDS 2.9; the status is.
    dds::PublicationMatchedStatus status;
    writer_->get_publication_matched_status(status);
    return static_cast<std::size_t>(std::max(0, status.current_count));
  }
  const std::string& topic() const override { return topic_; }
  std::uint64_t written() const { return written_.load(); }

 private:
  dds::Publisher* publisher_;
  dds::DataWriter* writer_;
  std::string topic_;
  std::atomic<std::uint64_t>& sent_;
  std::atomic<std::uint64_t>& refused_;
  std::atomic<std::uint64_t> written_{0};  // this writer's own, for the lockstep acknowledgement
  const std::function<std::int64_t()>* source_clock_;
};

/// Takes every available sample, validates it and hands it to the handler. Exceptions from the
/// handler are counted and logged: a bad sample or a bug in one callback never ends the node.
/// A lockstep member's reader keeps the samples instead, for deliver_due() at the next tick.
class ReaderCoreImpl final : public detail::ReaderCore, public dds::DataReaderListener {
 public:
  ReaderCoreImpl(dds::Subscriber* subscriber, dds::TopicDataType* type, std::string topic, Logger& log,
                 Counters& counters, detail::ErasedValidator validator, detail::ErasedHandler handler,
                 bool deferred, const std::function<void()>* on_kept)
      : subscriber_(subscriber),
        type_(type),
        topic_(std::move(topic)),
        log_(log),
        received_(counters.get(topic_ + ".received")),
        rejected_(counters.get(topic_ + ".rejected")),
        handler_errors_(counters.get(topic_ + ".handler_errors")),
        validator_(std::move(validator)),
        handler_(std::move(handler)),
        deferred_(deferred),
        on_kept_(on_kept) {}

  void attach(dds::DataReader* reader) { reader_ = reader; }

  ~ReaderCoreImpl() override {
    // Deleting the reader first guarantees no listener call is running or will run. No reader:
    // Fast DDS refused it (with security, a topic the host may not subscribe).
    if (reader_ != nullptr) {
      reader_->set_listener(nullptr);
      subscriber_->delete_datareader(reader_);
    }
    for (void* spare : spare_samples_) type_->deleteData(spare);
    for (const Kept& k : kept_) type_->deleteData(k.sample);
  }

  // Lock order: Fast DDS holds the reader's own mutex while it calls this listener, and
  // take_next_sample() locks it again (recursively). So no mutex of ours is ever held across a
  // call into the reader: that would be a "ours -> reader's" edge against the "reader's -> ours"
  // one, the inversion ThreadSanitizer reports (and a real deadlock if any other thread ever took
  // ours first and then the reader's). Ours are held only around our own state and the handler.
  void on_data_available(dds::DataReader* reader) override {
    if (deferred_) {
      keep_available(reader);
      return;
    }
    // Sample buffers are reused: an image's 300 kB vector keeps its capacity instead of being
    // allocated and freed per sample. Receive threads of different transports may call in
    // concurrently; each call takes its own buffer, so normally there is exactly one.
    void* sample = acquire_spare_sample();
    dds::SampleInfo info;
    while (reader->take_next_sample(sample, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      taken_.fetch_add(1, std::memory_order_relaxed);
      // One sample at a time through the validator and the handler, as a handler expects.
      std::lock_guard<std::mutex> handler_lock(handler_mutex_);
      if (accept(sample)) deliver(sample, ReceiveInfo{to_ns(info.source_timestamp), wall_now_ns()});
    }
    release_spare_sample(sample);
  }

  /// Lockstep member: hands the kept samples due at `tick_ns` to the handler, in arrival order.
  void deliver_due(std::int64_t tick_ns) {
    std::vector<Kept> due;
    {
      std::lock_guard<std::mutex> lock(kept_mutex_);
      auto not_due = std::stable_partition(kept_.begin(), kept_.end(), [&](const Kept& k) {
        return lockstep_sample_due(k.info.source_t_ns, tick_ns);
      });
      due.assign(kept_.begin(), not_due);
      kept_.erase(kept_.begin(), not_due);
    }
    for (const Kept& k : due) {
      {
        std::lock_guard<std::mutex> handler_lock(handler_mutex_);
        deliver(k.sample, k.info);
      }
      type_->deleteData(k.sample);
    }
  }

  std::size_t matched_writers() const override {
    dds::SubscriptionMatchedStatus status;
    reader_->get_subscription_matched_status(status);
    return static_cast<std::size_t>(std::max(0, status.current_count));
  }
  std::uint64_t received() const override { return received_.load(); }
  std::uint64_t rejected() const override { return rejected_.load(); }
  const std::string& topic() const override { return topic_; }
  /// Samples taken from DDS, rejected ones included: what the lockstep acknowledgement counts.
  std::uint64_t taken() const { return taken_.load(); }

 private:
  struct Kept {
    void* sample;
    ReceiveInfo info;
  };

  /// Lockstep member: takes every sample into its own buffer and keeps it for its tick (taken
  /// without our lock held, see the lock-order note at on_data_available).
  void keep_available(dds::DataReader* reader) {
    bool kept_any = false;
    dds::SampleInfo info;
    while (true) {
      void* sample = type_->createData();
      if (reader->take_next_sample(sample, &info) != ReturnCode_t::RETCODE_OK) {
        type_->deleteData(sample);
        break;
      }
      if (!info.valid_data) {
        type_->deleteData(sample);
        continue;
      }
      taken_.fetch_add(1, std::memory_order_relaxed);
      kept_any = true;
      bool accepted = false;
      {
        std::lock_guard<std::mutex> handler_lock(handler_mutex_);
        accepted = accept(sample);
      }
      if (!accepted) {
        type_->deleteData(sample);
        continue;
      }
      std::lock_guard<std::mutex> lock(kept_mutex_);
      kept_.push_back({sample, ReceiveInfo{to_ns(info.source_timestamp), wall_now_ns()}});
    }
    if (kept_any && on_kept_ != nullptr && *on_kept_) (*on_kept_)();
  }

  void* acquire_spare_sample() {
    {
      std::lock_guard<std::mutex> lock(spare_mutex_);
      if (!spare_samples_.empty()) {
        void* sample = spare_samples_.back();
        spare_samples_.pop_back();
        return sample;
      }
    }
    return type_->createData();
  }

  void release_spare_sample(void* sample) {
    std::lock_guard<std::mutex> lock(spare_mutex_);
    spare_samples_.push_back(sample);
  }

  /// False (counted, logged) when the validator refuses the sample.
  bool accept(const void* sample) {
    if (!validator_) return true;
    std::optional<std::string> reason;
    try {
      reason = validator_(sample);
    } catch (const std::exception& e) {
      reason = std::string("validator threw: ") + e.what();
    }
    if (!reason) return true;
    rejected_.fetch_add(1, std::memory_order_relaxed);
    std::uint64_t suppressed = 0;
    if (reject_log_.allow(&suppressed)) {
      log_.warn() << topic_ << ": rejected sample: " << *reason
                  << (suppressed ? " (" + std::to_string(suppressed) + " more since last report)" : "");
    }
    return false;
  }

  void deliver(const void* sample, const ReceiveInfo& info) {
    received_.fetch_add(1, std::memory_order_relaxed);
    try {
      handler_(sample, info);
    } catch (const std::exception& e) {
      handler_errors_.fetch_add(1, std::memory_order_relaxed);
      std::uint64_t suppressed = 0;
      if (error_log_.allow(&suppressed)) log_.error() << topic_ << ": handler failed: " << e.what();
    }
  }

  dds::Subscriber* subscriber_;
  dds::DataReader* reader_ = nullptr;
  dds::TopicDataType* type_;
  std::string topic_;
  Logger& log_;
  std::atomic<std::uint64_t>& received_;
  std::atomic<std::uint64_t>& rejected_;
  std::atomic<std::uint64_t>& handler_errors_;
  std::atomic<std::uint64_t> taken_{0};
  detail::ErasedValidator validator_;
  detail::ErasedHandler handler_;
  RateLimiter reject_log_;
  RateLimiter error_log_;
  std::mutex handler_mutex_;  // around accept() and deliver(): the validator, handler, rate limiters
  std::mutex spare_mutex_;
  std::vector<void*> spare_samples_;  // guarded by spare_mutex_
  const bool deferred_;
  const std::function<void()>* on_kept_;
  std::mutex kept_mutex_;
  std::vector<Kept> kept_;  // guarded by kept_mutex_
};

}  // namespace

/// Keeps the topics and endpoints other participants announce, for `mav topic list`.
class DiscoveryListener final : public dds::DomainParticipantListener {
 public:
  void on_publisher_discovery(dds::DomainParticipant*, eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) override {
    using S = eprosima::fastrtps::rtps::WriterDiscoveryInfo;
    update(info.info.topicName().to_string(), info.info.typeName().to_string(),
           info.status == S::DISCOVERED_WRITER ? 1 : (info.status == S::REMOVED_WRITER ? -1 : 0),
           0);
  }
  void on_subscriber_discovery(dds::DomainParticipant*, eprosima::fastrtps::rtps::ReaderDiscoveryInfo&& info) override {
    using S = eprosima::fastrtps::rtps::ReaderDiscoveryInfo;
    update(info.info.topicName().to_string(), info.info.typeName().to_string(), 0,
           info.status == S::DISCOVERED_READER ? 1 : (info.status == S::REMOVED_READER ? -1 : 0));
  }
  void on_participant_discovery(dds::DomainParticipant*, eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override {
    using S = eprosima::fastrtps::rtps::ParticipantDiscoveryInfo;
    std::lock_guard<std::mutex> lock(mutex_);
    std::ostringstream guid;
    guid << info.info.m_guid;
    if (info.status == S::DISCOVERED_PARTICIPANT) {
      participants_[guid.str()] = info.info.m_participantName.to_string();
    } else if (info.status == S::REMOVED_PARTICIPANT || info.status == S::DROPPED_PARTICIPANT) {
      participants_.erase(guid.str());
    }
  }

  std::vector<DiscoveredTopic> topics() const {
    std::lock_guard<std::mutex> lock(mutex_);
    std::vector<DiscoveredTopic> out;
    for (const auto& [name, t] : topics_) out.push_back(t);
    return out;
  }
  std::vector<std::string> participants() const {
    std::lock_guard<std::mutex> lock(mutex_);
    std::vector<std::string> out;
    for (const auto& [guid, name] : participants_) out.push_back(name);
    return out;
  }

 private:
  void update(const std::string& topic, const std::string& type, int writers, int readers) {
    std::lock_guard<std::mutex> lock(mutex_);
    DiscoveredTopic& t = topics_[topic];
    t.topic = topic;
    t.type_name = type;
    t.writers = std::max(0, t.writers + writers);
    t.readers = std::max(0, t.readers + readers);
  }

  mutable std::mutex mutex_;
  std::map<std::string, DiscoveredTopic> topics_;
  std::map<std::string, std::string> participants_;
};

struct Participant::Impl {
  ParticipantOptions options;
  Logger& log;
  Counters& counters;
  std::string qos_file;
  const qos::ProfileNames* profiles = nullptr;
  DiscoveryListener discovery;
  dds::DomainParticipant* participant = nullptr;
  dds::Publisher* publisher = nullptr;
  dds::Subscriber* subscriber = nullptr;
  std::mutex mutex;  // guards the topic/type maps: endpoints may be created from several threads
  std::map<std::string, dds::Topic*> topics;
  std::map<std::string, std::shared_ptr<dds::TypeSupport>> types;
  // Lockstep: the stamp of written samples, the member's "sample kept" hook, and every counted
  // endpoint in creation order (the order a member's tick delivers in).
  std::function<std::int64_t()> source_clock;
  std::function<void()> on_sample_kept;
  std::set<std::string> exempt_topics;
  mutable std::mutex endpoints_mutex;
  std::vector<std::weak_ptr<WriterCoreImpl>> counted_writers;
  std::vector<std::weak_ptr<ReaderCoreImpl>> counted_readers;

  bool counted(const std::string& topic) const {
    return options.lockstep != LockstepRole::kNone && exempt_topics.count(topic) == 0;
  }

  Impl(const ParticipantOptions& o, Logger& l, Counters& c) : options(o), log(l), counters(c) {}

  dds::Topic* topic_for(const std::string& topic_name, std::unique_ptr<dds::TopicDataType>& type,
                        dds::TopicDataType** type_out) {
    std::lock_guard<std::mutex> lock(mutex);
    const std::string type_name = type->getName();
    auto type_it = types.find(type_name);
    if (type_it == types.end()) {
      // Wrapped so that a payload the generated deserialize throws on is dropped, not fatal
      // (guarded_type.hpp).
      auto support = std::make_shared<dds::TypeSupport>(new GuardedType(std::move(type)));
      if (support->register_type(participant) != ReturnCode_t::RETCODE_OK) {
        throw std::runtime_error("cannot register type " + type_name);
      }
      type_it = types.emplace(type_name, support).first;
    }
    *type_out = type_it->second->get();
    auto topic_it = topics.find(topic_name);
    if (topic_it != topics.end()) {
      if (topic_it->second->get_type_name() != type_name) {
        throw std::runtime_error("topic " + topic_name + " already has type " + topic_it->second->get_type_name() +
                                 ", not " + type_name);
      }
      return topic_it->second;
    }
    dds::Topic* t = participant->create_topic(topic_name, type_name, dds::TOPIC_QOS_DEFAULT);
    if (t == nullptr) throw std::runtime_error("cannot create topic " + topic_name);
    topics.emplace(topic_name, t);
    return t;
  }
};

void disable_intraprocess_delivery() {
  eprosima::fastrtps::LibrarySettingsAttributes settings;
  settings.intraprocess_delivery = eprosima::fastrtps::INTRAPROCESS_OFF;
  eprosima::fastrtps::xmlparser::XMLProfileManager::library_settings(settings);
}

Participant::Participant(const ParticipantOptions& options, Logger& log, Counters& counters)
    : impl_(std::make_unique<Impl>(options, log, counters)) {
  if (options.domain_id < 0 || options.domain_id > 230) {
    throw std::invalid_argument("domain id must be in [0, 230], got " + std::to_string(options.domain_id));
  }
  // Before anything touches Fast DDS: a bad directory is refused with the file and the reason.
  if (!options.security_dir.empty()) require_valid_security(options.security_dir, options.host);
  impl_->exempt_topics.insert(options.lockstep_exempt_topics.begin(), options.lockstep_exempt_topics.end());
  impl_->qos_file = options.qos_file.empty() ? qos::default_profiles_file() : options.qos_file;
  impl_->profiles = &qos::load(impl_->qos_file);
  qos::require(impl_->qos_file, impl_->profiles->participants, "participant", options.participant_profile);

  auto* factory = dds::DomainParticipantFactory::get_instance();
  dds::DomainParticipantQos pqos;
  if (factory->get_participant_qos_from_profile(options.participant_profile, pqos) != ReturnCode_t::RETCODE_OK) {
    throw std::runtime_error("Fast DDS has no participant profile '" + options.participant_profile + "'");
  }
  pqos.name(options.name);
  if (!options.security_dir.empty()) add_security_properties(options.security_dir, options.host, pqos);
  TransportRequest request;
  request.transport = options.transport;
  request.domain_id = options.domain_id;
  request.host = options.host;
  request.link = options.link;
  if (options.transport == Transport::kLossyUdp) {
    options.link.validate();
    request.counters = {&counters.get("link.emulated"), &counters.get("link.lost"),
                        &counters.get("link.queue_drops"), &counters.get("link.bytes")};
  }
  // The lock (lossy-udp, tcp) keeps the probed ports ours until Fast DDS has bound them.
  const std::unique_ptr<PortProbeLock> probe_lock = apply_transport(request, pqos);

  dds::StatusMask mask = dds::StatusMask::none();
  impl_->participant = factory->create_participant(options.domain_id, pqos, &impl_->discovery, mask);
  if (impl_->participant == nullptr) {
    throw std::runtime_error("Fast DDS refused to create a participant on domain " + std::to_string(options.domain_id) +
                             " with transport " + std::string(to_string(options.transport)) +
                             (options.security_dir.empty() ? "" : " and security " + options.security_dir + " as host " +
                                                                      options.host));
  }
  if (options.transport == Transport::kLossyUdp) {
    const auto id = pqos.wire_protocol().participant_id;
    if (options.link.enabled() && host_block(options.host).side != LinkSide::kNone) {
      log.info() << "lossy-udp: host " << options.host << " (participant id " << id << "), link "
                 << to_link_spec(options.link) << " on traffic to the other side of the radio link";
    } else {
      log.debug() << "lossy-udp: host '" << options.host << "' (participant id " << id << "), no link emulation";
    }
  }
  impl_->publisher = impl_->participant->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
  impl_->subscriber = impl_->participant->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
  if (impl_->publisher == nullptr || impl_->subscriber == nullptr) {
    throw std::runtime_error("cannot create the DDS publisher/subscriber");
  }
}

Participant::~Participant() {
  if (impl_->participant == nullptr) return;
  // Endpoints handed out as shared_ptr must be gone by now; delete_contained_entities catches
  // any that a caller leaked so the participant itself can always be deleted.
  impl_->participant->delete_contained_entities();
  dds::DomainParticipantFactory::get_instance()->delete_participant(impl_->participant);
}

const ParticipantOptions& Participant::options() const { return impl_->options; }
Logger& Participant::log() { return impl_->log; }
Counters& Participant::counters() { return impl_->counters; }

std::shared_ptr<detail::WriterCore> Participant::create_writer(std::unique_ptr<dds::TopicDataType> type,
                                                               const std::string& topic, const std::string& profile) {
  qos::require(impl_->qos_file, impl_->profiles->writers, "data_writer", profile);
  dds::TopicDataType* raw_type = nullptr;
  dds::Topic* t = impl_->topic_for(topic, type, &raw_type);
  dds::DataWriterQos wqos;
  impl_->publisher->get_datawriter_qos_from_profile(profile, wqos);
  if (impl_->options.lockstep != LockstepRole::kNone) make_lockstep_safe(wqos);
  dds::DataWriter* writer = impl_->publisher->create_datawriter(t, wqos);
  if (writer == nullptr) {
    throw std::runtime_error("cannot create a writer on " + topic + " with profile " + profile +
                             (impl_->options.security_dir.empty()
                                  ? std::string()
                                  : " (with security: does host '" + impl_->options.host + "' have permission to publish it?)"));
  }
  const bool counted = impl_->counted(topic);
  auto core = std::make_shared<WriterCoreImpl>(impl_->publisher, writer, topic, impl_->counters.get(topic + ".sent"),
                                               impl_->counters.get(topic + ".refused"),
                                               impl_->options.lockstep != LockstepRole::kNone ? &impl_->source_clock : nullptr);
  if (counted) {
    std::lock_guard<std::mutex> lock(impl_->endpoints_mutex);
    impl_->counted_writers.push_back(core);
  }
  return core;
}

std::shared_ptr<detail::ReaderCore> Participant::create_reader(std::unique_ptr<dds::TopicDataType> type,
                                                               const std::string& topic, const std::string& profile,
                                                               detail::ErasedValidator validator,
                                                               detail::ErasedHandler handler) {
  qos::require(impl_->qos_file, impl_->profiles->readers, "data_reader", profile);
  dds::TopicDataType* raw_type = nullptr;
  dds::Topic* t = impl_->topic_for(topic, type, &raw_type);
  const bool counted = impl_->counted(topic);
  const bool deferred = counted && impl_->options.lockstep == LockstepRole::kMember;
  auto core = std::make_shared<ReaderCoreImpl>(impl_->subscriber, raw_type, topic, impl_->log, impl_->counters,
                                               std::move(validator), std::move(handler), deferred,
                                               deferred ? &impl_->on_sample_kept : nullptr);
  dds::DataReaderQos rqos;
  impl_->subscriber->get_datareader_qos_from_profile(profile, rqos);
  if (impl_->options.lockstep != LockstepRole::kNone) make_lockstep_safe(rqos);
  if (counted) {
    // Registered before DDS can call it: a sample taken now is counted in the next ack.
    std::lock_guard<std::mutex> lock(impl_->endpoints_mutex);
    impl_->counted_readers.push_back(core);
  }
  dds::DataReader* reader = impl_->subscriber->create_datareader(t, rqos, core.get(), dds::StatusMask::data_available());
  if (reader == nullptr) {
    throw std::runtime_error("cannot create a reader on " + topic + " with profile " + profile +
                             (impl_->options.security_dir.empty()
                                  ? std::string()
                                  : " (with security: does host '" + impl_->options.host + "' have permission to subscribe it?)"));
  }
  core->attach(reader);
  return core;
}

std::shared_ptr<detail::ReaderCore> Participant::create_raw_reader(const std::string& type_name, bool keyed,
                                                                   const std::string& topic,
                                                                   const std::string& profile,
                                                                   std::function<void(const RawSample&)> handler) {
  auto type = std::make_unique<RawBytesType>(type_name, keyed);
  detail::ErasedHandler erased = [h = std::move(handler)](const void* s, const ReceiveInfo& info) {
    RawSample sample{static_cast<const RawBytes*>(s)->bytes, info};
    h(sample);
  };
  return create_reader(std::move(type), topic, profile, {}, std::move(erased));
}

std::shared_ptr<detail::ReaderCore> Participant::create_raw_view_reader(
    const std::string& type_name, bool keyed, const std::string& topic, const std::string& profile,
    std::function<void(std::span<const std::uint8_t>, const ReceiveInfo&)> handler) {
  auto type = std::make_unique<RawBytesType>(type_name, keyed);
  detail::ErasedHandler erased = [h = std::move(handler)](const void* s, const ReceiveInfo& info) {
    const auto& bytes = static_cast<const RawBytes*>(s)->bytes;
    h(std::span<const std::uint8_t>(bytes.data(), bytes.size()), info);
  };
  return create_reader(std::move(type), topic, profile, {}, std::move(erased));
}

void Participant::set_source_clock(std::function<std::int64_t()> now_ns) { impl_->source_clock = std::move(now_ns); }

void Participant::set_lockstep_activity(std::function<void()> on_sample_kept) {
  impl_->on_sample_kept = std::move(on_sample_kept);
}

void Participant::deliver_lockstep(std::int64_t tick_ns) {
  std::vector<std::shared_ptr<ReaderCoreImpl>> readers;
  {
    std::lock_guard<std::mutex> lock(impl_->endpoints_mutex);
    for (const auto& weak : impl_->counted_readers) {
      if (auto r = weak.lock()) readers.push_back(std::move(r));
    }
  }
  for (const auto& r : readers) r->deliver_due(tick_ns);
}

LockstepCounts Participant::lockstep_counts() const {
  // Per topic: samples of all this participant's writers added up; a topic read by two readers
  // counts as taken only as far as both took it. Matched: the least of any endpoint.
  std::map<std::string, LockstepTopicCount> sent, received;
  {
    std::lock_guard<std::mutex> lock(impl_->endpoints_mutex);
    for (const auto& weak : impl_->counted_writers) {
      const auto w = weak.lock();
      if (!w) continue;
      const auto matched = static_cast<std::uint32_t>(w->matched_readers());
      auto [it, fresh] = sent.try_emplace(w->topic(), LockstepTopicCount{w->topic(), 0, matched});
      it->second.count += w->written();
      if (!fresh) it->second.matched = std::min(it->second.matched, matched);
    }
    for (const auto& weak : impl_->counted_readers) {
      const auto r = weak.lock();
      if (!r) continue;
      const auto matched = static_cast<std::uint32_t>(r->matched_writers());
      auto [it, fresh] = received.try_emplace(r->topic(), LockstepTopicCount{r->topic(), r->taken(), matched});
      if (!fresh) {
        it->second.count = std::min(it->second.count, r->taken());
        it->second.matched = std::min(it->second.matched, matched);
      }
    }
  }
  LockstepCounts out;
  for (auto& [topic, c] : sent) out.sent.push_back(std::move(c));
  for (auto& [topic, c] : received) out.received.push_back(std::move(c));
  return out;
}

std::vector<DiscoveredTopic> Participant::discovered_topics() const { return impl_->discovery.topics(); }
std::vector<std::string> Participant::discovered_participants() const { return impl_->discovery.participants(); }

}  // namespace mav::runtime
