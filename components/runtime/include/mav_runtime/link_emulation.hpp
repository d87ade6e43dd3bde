#pragma once
// Emulation of the radio link between the vehicle and the base station: loss (independent or
// bursty), one-way delay with jitter and a bandwidth cap, decided per datagram by a pure,
// seeded model. The paper's system streams the front camera to the base station and sends the
// planned trajectory back (Sec. III, Fig. 2); this is how a deploy on one machine sees what that
// link does to the streams. Pure: no Fast DDS here, the transport that applies it is in runtime/src.
//
//   auto options = parse_link_spec("loss=10,burst=3,delay_ms=20,jitter_ms=5,rate_mbps=10");
//   LinkModel link(options);
//   LinkDecision d = link.on_datagram(now_ns, bytes);   // dropped? else leaves at d.leave_ns
#include <cstddef>
#include <cstdint>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>
#include <string_view>

namespace mav::runtime {

struct LinkEmulationOptions {
  /// Long-run fraction of datagrams lost on the air, percent [0, 100].
  double loss_percent = 0.0;
  /// Mean loss-burst length in datagrams, [1, 1000]. Exactly 1: independent (Bernoulli) loss,
  /// whose bursts then average 1 / (1 - loss) datagrams. Above 1: the two-state Gilbert model
  /// (the Gilbert-Elliott chain with a lossless good and an all-losing bad state) whose bad
  /// state lasts `burst` datagrams on average; it needs burst >= loss / (1 - loss).
  double burst = 1.0;
  /// One-way delay, ms [0, 10000], added after serialisation.
  double delay_ms = 0.0;
  /// Each datagram's delay is uniform in [delay_ms - jitter_ms, delay_ms + jitter_ms]; [0, delay_ms].
  double jitter_ms = 0.0;
  /// Bandwidth cap, Mbit/s (1e6 bit/s) [0, 100000]; 0 = unlimited.
  double rate_mbps = 0.0;
  /// Bytes that may wait for the capped link before new datagrams are tail-dropped,
  /// [65536, 1e9]: at least one largest UDP datagram (Fast DDS sends up to 65500 B), or a
  /// large datagram could never enter. 1 MiB holds 0.84 s at 10 Mbit/s; used with rate_mbps > 0.
  std::size_t queue_limit_bytes = 1024 * 1024;
  /// Seed of the loss and jitter draws: the same seed and traffic give the same decisions.
  std::uint64_t seed = 1;
  /// A total outage (the vehicle out of radio range, the base station's radio reset): every
  /// datagram is lost from outage_at_s after the first datagram through the link for outage_s,
  /// s [0, 1e6] (outage_s 0: none). Each side's link starts at its process's first datagram;
  /// hosts started together by mav launch start within a fraction of a second of each other.
  double outage_at_s = 0.0;
  double outage_s = 0.0;

  /// True when the options change anything (some loss, delay, rate cap or an outage).
  bool enabled() const;
  /// Throws std::invalid_argument naming the field, its value and the allowed range.
  void validate() const;
};

/// "loss=10,burst=3,delay_ms=20,jitter_ms=5,rate_mbps=10,queue_bytes=65536,seed=1": any subset,
/// in any order; "" or "off" means no emulation. Throws std::invalid_argument naming the bad
/// item and listing the allowed keys with their ranges (link_spec_help()).
LinkEmulationOptions parse_link_spec(std::string_view spec);

/// What parse_link_spec() throws: what() is "link spec '<spec>': <reason>; expected <help>",
/// reason() the middle part alone (for messages that name the file and key themselves).
class LinkSpecError : public std::invalid_argument {
 public:
  LinkSpecError(std::string_view spec, const std::string& reason);
  const std::string& reason() const { return reason_; }

 private:
  std::string reason_;
};

/// The allowed forms, for error messages and --help.
std::string link_spec_help();

/// The options as a spec parse_link_spec() reads back to the same values ("off" when
/// disabled); only keys that differ from the defaults are written.
std::string to_link_spec(const LinkEmulationOptions& options);

/// Why a datagram did not arrive.
enum class LinkDrop { kNone, kLoss, kQueueFull, kOutage };

struct LinkDecision {
  LinkDrop drop = LinkDrop::kNone;
  /// When the datagram leaves the far end of the link (same clock as `now_ns`); only
  /// meaningful when not dropped.
  std::int64_t leave_ns = 0;
  bool dropped() const { return drop != LinkDrop::kNone; }
};

/// Counts over the life of a model.
struct LinkStats {
  std::uint64_t datagrams = 0;
  std::uint64_t lost = 0;        // lost on the air (loss model)
  std::uint64_t queue_drops = 0; // tail-dropped at the rate cap's full queue
  std::uint64_t outage_drops = 0; // sent while the link was down (outage_at_s, outage_s)
  std::uint64_t bytes_delivered = 0;
};

/// One direction of the link: a FIFO queue in front of a serialiser of rate_mbps, then the
/// air (loss) and the propagation delay with jitter.
///   - Rate cap: a datagram of B bytes arriving at t starts when the serialiser is free
///     (max(t, busy_until)) and takes B * 8 / rate; the backlog is what the serialiser still has
///     to send, (busy_until - t) * rate / 8, and a datagram that would push it above
///     queue_limit_bytes is dropped (tail drop, it costs no link time).
///   - Loss: a datagram that got through the queue has used its air time, then the loss chain
///     decides if it arrives.
///   - Outage: from outage_at_s after the first datagram, for outage_s, nothing gets through
///     (nothing enters the queue or draws from the loss chain either).
///   - Delay: leave = serialised + delay + uniform jitter, but never before the previous
///     datagram's leave time: a single radio link delivers in order, so jitter stretches gaps
///     but never reorders (with dense traffic the delays bunch towards the upper bound).
/// Not thread-safe: the transport serialises calls.
class LinkModel {
 public:
  /// Throws std::invalid_argument for invalid options.
  explicit LinkModel(const LinkEmulationOptions& options);

  LinkDecision on_datagram(std::int64_t now_ns, std::size_t bytes);

  const LinkEmulationOptions& options() const { return options_; }
  const LinkStats& stats() const { return stats_; }

 private:
  bool draw_loss();

  LinkEmulationOptions options_;
  std::mt19937_64 loss_rng_;    // separate streams: changing the jitter leaves the loss
  std::mt19937_64 jitter_rng_;  // pattern of a seed as it was
  double p_good_to_bad_ = 0.0;  // Gilbert chain, per datagram
  double p_bad_to_good_ = 1.0;
  bool bad_state_ = false;
  bool first_draw_ = false;
  std::int64_t busy_until_ns_ = 0;  // when the serialiser has sent everything queued
  std::int64_t last_leave_ns_ = 0;
  bool any_sent_ = false;
  std::optional<std::int64_t> first_datagram_ns_;  // the outage's origin
  LinkStats stats_;
};

}  // namespace mav::runtime
