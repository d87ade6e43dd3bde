#pragma once
// Forward error correction for large messages (a 640x480 JPEG, ~50 kB) sent over the lossy
// radio link as many small best-effort datagrams.
//
// Why: a 50 kB frame cut into ~40 datagrams arrives whole under 10 % independent loss only
// 0.9^40 = 1.5 % of the time, and retransmission (reliable QoS) adds round trips and
// head-of-line blocking that a live video stream cannot afford. With a systematic
// Reed-Solomon erasure code (erasure_code.hpp) the frame's k data shards get m parity shards
// and ANY k of the n = k + m decode it: at the default 25 % parity (k = 44, m = 11 for 50 kB)
// the frame is lost only when more than 11 of its 55 datagrams are, P(Bin(55, 0.1) > 11) =
// 0.7 % of frames at 10 % loss instead of 98.5 % (and 1.4e-5 at 5 % loss), for 25 % more
// bytes on the air.
//
// The assembler keeps at most max_frames_in_flight incomplete frames and abandons the oldest
// beyond that: memory stays bounded whatever the link does (a frame that lost more than m
// shards never completes), and video only needs the newest frame anyway.
#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <utility>
#include <vector>

#include "mav_config/config.hpp"
#include "mav_link_fec/erasure_code.hpp"

namespace mav::link_fec {

struct FecOptions {
  /// Bytes of frame data per shard: with the shard header and the RTPS headers one datagram
  /// stays under a 1400 B radio MTU. [64, 60000]
  std::size_t shard_payload_bytes = 1150;
  /// Parity shards per data shard: m = max(min_parity_shards, ceil(parity_ratio * k)). [0, 4]
  double parity_ratio = 0.25;
  /// Floor on m, so that small frames (k of 1 or 2) still survive a lost datagram. [0, 100]
  std::size_t min_parity_shards = 2;
  /// Cap on n = k + m (GF(2^8) allows 255); larger frames get larger shards. [2, 255]
  std::size_t max_total_shards = 255;

  /// ConfigError naming the key and its range; also refuses a cap that even k = 1 exceeds.
  void validate() const;
  /// Keys as above; unknown keys are refused; a null node gives the defaults.
  static FecOptions from_config(const config::Node& node);
};

/// One datagram's worth: the frame it belongs to, where it sits in the code, and its bytes.
struct Shard {
  std::uint32_t frame_id = 0;
  std::uint16_t index = 0;         ///< [0, k) data, [k, n) parity
  std::uint16_t data_shards = 0;   ///< k
  std::uint16_t total_shards = 0;  ///< n = k + m
  std::uint32_t frame_bytes = 0;
  /// Exactly ceil(frame_bytes / k) bytes; the last data shard is zero padded.
  std::vector<std::uint8_t> payload;
};

/// (k, m) chosen for a frame of `frame_bytes` under `options` (validated), and the shard size.
struct ShardLayout {
  std::size_t data_shards = 1;
  std::size_t parity_shards = 0;
  std::size_t shard_bytes = 0;
};
ShardLayout choose_layout(const FecOptions& options, std::size_t frame_bytes);

/// Shares ErasureCode instances by (k, m); thread safe, bounded in size.
class ErasureCodeCache {
 public:
  ErasureCodeCache() = default;
  // Copyable so that encoders and assemblers are; the copy shares the (immutable) codes.
  ErasureCodeCache(const ErasureCodeCache& other);
  ErasureCodeCache& operator=(const ErasureCodeCache& other);

  std::shared_ptr<const ErasureCode> get(std::size_t k, std::size_t m) const;

 private:
  mutable std::mutex mutex_;
  mutable std::map<std::pair<std::size_t, std::size_t>, std::shared_ptr<const ErasureCode>> codes_;
};

class FrameEncoder {
 public:
  /// Validates the options (ConfigError).
  explicit FrameEncoder(FecOptions options);
  const FecOptions& options() const { return options_; }

  /// The n shards of one frame, data first. k = max(1, ceil(frame_bytes / shard_payload_bytes))
  /// unless k + m would exceed max_total_shards: then k shrinks and the shards grow instead of
  /// failing. An empty frame gives one empty data shard plus parity. std::invalid_argument when
  /// frame is null with frame_bytes > 0 or frame_bytes exceeds 2^32 - 1. Safe to call from
  /// several threads at once.
  std::vector<Shard> encode(std::uint32_t frame_id, const std::uint8_t* frame, std::size_t frame_bytes) const;

 private:
  FecOptions options_;
  ErasureCodeCache codes_;
};

struct FrameAssemblerOptions {
  /// Incomplete frames kept; beyond that the oldest is abandoned. [1, 1024]
  std::size_t max_frames_in_flight = 8;
};

/// Collects shards of many frames and hands each frame out once, as soon as k distinct shards
/// of it arrived. Not thread safe: one assembler per receiving thread.
class FrameAssembler {
 public:
  using Options = FrameAssemblerOptions;
  struct Counters {
    std::uint64_t shards_accepted = 0;   ///< stored toward an incomplete frame (incl. the one completing it)
    std::uint64_t shards_duplicate = 0;  ///< index already held for that frame
    std::uint64_t shards_late = 0;       ///< for a frame already completed or abandoned, or older than all in flight when full
    std::uint64_t shards_rejected = 0;   ///< inconsistent header or payload size
    std::uint64_t frames_completed = 0;  ///< handed out
    std::uint64_t frames_recovered = 0;  ///< of those, needed parity (some data shard was lost)
    std::uint64_t frames_abandoned = 0;  ///< dropped incomplete to stay within max_frames_in_flight
  };

  /// std::invalid_argument when max_frames_in_flight is outside [1, 1024].
  explicit FrameAssembler(Options options = {});

  /// The frame's bytes (exactly frame_bytes) when this shard makes it decodable, else nullopt.
  /// Never returns the same frame id twice (while it is among the last kRememberedFrames done).
  std::optional<std::vector<std::uint8_t>> add(const Shard& shard);

  const Counters& counters() const { return counters_; }
  std::size_t frames_in_flight() const { return pending_.size(); }

  /// Completed or abandoned frame ids remembered to recognise their late shards.
  static constexpr std::size_t kRememberedFrames = 64;

 private:
  struct Pending {
    std::uint32_t frame_id = 0;
    std::size_t data_shards = 0;
    std::size_t total_shards = 0;
    std::uint32_t frame_bytes = 0;
    std::size_t received = 0;
    std::vector<std::vector<std::uint8_t>> shards;  ///< by index; empty vector = not received
    std::vector<bool> have;
  };

  bool is_done(std::uint32_t frame_id) const;
  void remember_done(std::uint32_t frame_id);
  std::optional<std::vector<std::uint8_t>> complete(std::size_t pending_index);

  Options options_;
  Counters counters_;
  std::vector<Pending> pending_;
  std::vector<std::uint32_t> done_;  ///< ring of kRememberedFrames ids
  std::size_t done_next_ = 0;
  ErasureCodeCache codes_;
};

/// Wrap-around-safe "a was sent before b" for 32-bit frame ids (serial number arithmetic).
constexpr bool frame_id_before(std::uint32_t a, std::uint32_t b) {
  return static_cast<std::int32_t>(a - b) < 0;
}

}  // namespace mav::link_fec
