#include <algorithm>
#include <cstring>
#include <stdexcept>
#include <string>

#include "mav_link_fec/frame_fec.hpp"

namespace mav::link_fec {

FrameAssembler::FrameAssembler(Options options) : options_(options) {
  if (options_.max_frames_in_flight < 1 || options_.max_frames_in_flight > 1024)
    throw std::invalid_argument("FrameAssembler: max_frames_in_flight must be in [1, 1024], got " +
                                std::to_string(options_.max_frames_in_flight));
  done_.reserve(kRememberedFrames);
}

bool FrameAssembler::is_done(std::uint32_t frame_id) const {
  return std::find(done_.begin(), done_.end(), frame_id) != done_.end();
}

void FrameAssembler::remember_done(std::uint32_t frame_id) {
  if (done_.size() < kRememberedFrames) {
    done_.push_back(frame_id);
  } else {
    done_[done_next_] = frame_id;
    done_next_ = (done_next_ + 1) % kRememberedFrames;
  }
}

std::optional<std::vector<std::uint8_t>> FrameAssembler::add(const Shard& s) {
  // A header that cannot come from FrameEncoder: drop it before it allocates anything.
  const std::size_t k = s.data_shards;
  const std::size_t n = s.total_shards;
  if (k == 0 || n > 255 || n < k || s.index >= n) {
    ++counters_.shards_rejected;
    return std::nullopt;
  }
  const std::size_t shard_bytes = (static_cast<std::size_t>(s.frame_bytes) + k - 1) / k;
  if (s.payload.size() != shard_bytes) {
    ++counters_.shards_rejected;
    return std::nullopt;
  }
  if (is_done(s.frame_id)) {
    ++counters_.shards_late;
    return std::nullopt;
  }

  auto it = std::find_if(pending_.begin(), pending_.end(), [&](const Pending& p) { return p.frame_id == s.frame_id; });
  if (it != pending_.end()) {
    if (it->data_shards != k || it->total_shards != n || it->frame_bytes != s.frame_bytes) {
      ++counters_.shards_rejected;
      return std::nullopt;
    }
    if (it->have[s.index]) {
      ++counters_.shards_duplicate;
      return std::nullopt;
    }
  } else {
    // Full and older than everything in flight: it would be the one abandoned at once.
    if (pending_.size() >= options_.max_frames_in_flight &&
        std::all_of(pending_.begin(), pending_.end(), [&](const Pending& p) { return frame_id_before(s.frame_id, p.frame_id); })) {
      ++counters_.shards_late;
      return std::nullopt;
    }
    Pending p;
    p.frame_id = s.frame_id;
    p.data_shards = k;
    p.total_shards = n;
    p.frame_bytes = s.frame_bytes;
    p.shards.resize(n);
    p.have.assign(n, false);
    pending_.push_back(std::move(p));
    if (pending_.size() > options_.max_frames_in_flight) {
      auto oldest = std::min_element(pending_.begin(), pending_.end(),
                                     [](const Pending& a, const Pending& b) { return frame_id_before(a.frame_id, b.frame_id); });
      remember_done(oldest->frame_id);
      pending_.erase(oldest);
      ++counters_.frames_abandoned;
    }
    it = std::find_if(pending_.begin(), pending_.end(), [&](const Pending& q) { return q.frame_id == s.frame_id; });
  }

  it->shards[s.index] = s.payload;
  it->have[s.index] = true;
  ++it->received;
  ++counters_.shards_accepted;
  if (it->received < it->data_shards) return std::nullopt;
  return complete(static_cast<std::size_t>(it - pending_.begin()));
}

std::optional<std::vector<std::uint8_t>> FrameAssembler::complete(std::size_t pending_index) {
  Pending p = std::move(pending_[pending_index]);
  pending_.erase(pending_.begin() + static_cast<std::ptrdiff_t>(pending_index));
  remember_done(p.frame_id);

  const std::size_t k = p.data_shards;
  const std::size_t shard_bytes = (static_cast<std::size_t>(p.frame_bytes) + k - 1) / k;
  const bool recovered = !std::all_of(p.have.begin(), p.have.begin() + static_cast<std::ptrdiff_t>(k), [](bool b) { return b; });
  std::vector<std::uint8_t> frame(k * shard_bytes);
  if (shard_bytes > 0) {
    std::vector<ShardView> present;
    present.reserve(p.received);
    for (std::size_t i = 0; i < p.total_shards; ++i)
      if (p.have[i]) present.push_back({i, p.shards[i].data()});
    std::vector<std::uint8_t*> out(k);
    for (std::size_t j = 0; j < k; ++j) out[j] = frame.data() + j * shard_bytes;
    if (!codes_.get(k, p.total_shards - k)->decode(present, shard_bytes, out)) {
      ++counters_.frames_abandoned;  // unreachable with k distinct shards of a Cauchy code
      return std::nullopt;
    }
  }
  frame.resize(p.frame_bytes);
  ++counters_.frames_completed;
  if (recovered) ++counters_.frames_recovered;
  return frame;
}

}  // namespace mav::link_fec
