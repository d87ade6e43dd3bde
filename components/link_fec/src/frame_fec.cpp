#include "mav_link_fec/frame_fec.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>

namespace mav::link_fec {

namespace {

constexpr const char* kOptionsName = "link_fec::FecOptions";
/// Distinct (k, m) codes kept; frames of one stream use a handful, so this never evicts in
/// practice but bounds memory if frame sizes are all over the place.
constexpr std::size_t kMaxCachedCodes = 64;

/// m for k data shards. The epsilon keeps 0.1 * 30 = 3.0000000000000004 at 3, not 4.
std::size_t parity_for(const FecOptions& o, std::size_t k) {
  const auto by_ratio = static_cast<std::size_t>(std::ceil(o.parity_ratio * static_cast<double>(k) - 1e-9));
  return std::max(o.min_parity_shards, by_ratio);
}

}  // namespace

void FecOptions::validate() const {
  config::check_in_range(kOptionsName, "shard_payload_bytes", static_cast<double>(shard_payload_bytes), {64, 60000});
  config::check_in_range(kOptionsName, "parity_ratio", parity_ratio, {0, 4});
  config::check_in_range(kOptionsName, "min_parity_shards", static_cast<double>(min_parity_shards), {0, 100});
  config::check_in_range(kOptionsName, "max_total_shards", static_cast<double>(max_total_shards), {2, 255});
  const std::size_t smallest = 1 + parity_for(*this, 1);
  if (smallest > max_total_shards)
    throw config::ConfigError(kOptionsName, "max_total_shards",
                              "at least 1 + max(min_parity_shards, ceil(parity_ratio)) = " + std::to_string(smallest) +
                                  " so that a one-shard frame fits",
                              std::to_string(max_total_shards));
}

FecOptions FecOptions::from_config(const config::Node& node) {
  FecOptions o;
  if (node.is_null()) return o;
  node.reject_unknown_keys({"shard_payload_bytes", "parity_ratio", "min_parity_shards", "max_total_shards"});
  o.shard_payload_bytes = static_cast<std::size_t>(
      node.get_int("shard_payload_bytes", static_cast<std::int64_t>(o.shard_payload_bytes), {64, 60000}));
  o.parity_ratio = node.get_double("parity_ratio", o.parity_ratio, {0, 4});
  o.min_parity_shards = static_cast<std::size_t>(
      node.get_int("min_parity_shards", static_cast<std::int64_t>(o.min_parity_shards), {0, 100}));
  o.max_total_shards = static_cast<std::size_t>(
      node.get_int("max_total_shards", static_cast<std::int64_t>(o.max_total_shards), {2, 255}));
  o.validate();
  return o;
}

ShardLayout choose_layout(const FecOptions& o, std::size_t frame_bytes) {
  const std::size_t wanted = std::max<std::size_t>(1, (frame_bytes + o.shard_payload_bytes - 1) / o.shard_payload_bytes);
  std::size_t k = std::min(wanted, o.max_total_shards - 1);
  // Fewer, larger shards rather than failing: the largest k whose n still fits (validate()
  // guarantees k = 1 does). m grows with k, so this scans down from the cap.
  while (k > 1 && k + parity_for(o, k) > o.max_total_shards) --k;
  ShardLayout l;
  l.data_shards = k;
  l.parity_shards = parity_for(o, k);
  l.shard_bytes = (frame_bytes + k - 1) / k;
  return l;
}

ErasureCodeCache::ErasureCodeCache(const ErasureCodeCache& other) {
  const std::lock_guard<std::mutex> lock(other.mutex_);
  codes_ = other.codes_;
}

ErasureCodeCache& ErasureCodeCache::operator=(const ErasureCodeCache& other) {
  if (this == &other) return *this;
  const std::scoped_lock lock(mutex_, other.mutex_);
  codes_ = other.codes_;
  return *this;
}

std::shared_ptr<const ErasureCode> ErasureCodeCache::get(std::size_t k, std::size_t m) const {
  const std::lock_guard<std::mutex> lock(mutex_);
  auto it = codes_.find({k, m});
  if (it != codes_.end()) return it->second;
  if (codes_.size() >= kMaxCachedCodes) codes_.clear();  // callers hold their own shared_ptr
  auto code = std::make_shared<const ErasureCode>(k, m);
  codes_.emplace(std::make_pair(k, m), code);
  return code;
}

FrameEncoder::FrameEncoder(FecOptions options) : options_(options) { options_.validate(); }

std::vector<Shard> FrameEncoder::encode(std::uint32_t frame_id, const std::uint8_t* frame, std::size_t frame_bytes) const {
  if (frame_bytes > std::numeric_limits<std::uint32_t>::max())
    throw std::invalid_argument("FrameEncoder::encode: frame_bytes " + std::to_string(frame_bytes) +
                                " exceeds the 32-bit limit of the shard header");
  if (frame == nullptr && frame_bytes > 0)
    throw std::invalid_argument("FrameEncoder::encode: frame is null but frame_bytes is " + std::to_string(frame_bytes));
  const ShardLayout l = choose_layout(options_, frame_bytes);
  const std::size_t n = l.data_shards + l.parity_shards;

  std::vector<Shard> shards(n);
  for (std::size_t i = 0; i < n; ++i) {
    Shard& s = shards[i];
    s.frame_id = frame_id;
    s.index = static_cast<std::uint16_t>(i);
    s.data_shards = static_cast<std::uint16_t>(l.data_shards);
    s.total_shards = static_cast<std::uint16_t>(n);
    s.frame_bytes = static_cast<std::uint32_t>(frame_bytes);
    s.payload.assign(l.shard_bytes, 0);  // zeros are the last data shard's padding
  }
  if (l.shard_bytes == 0) return shards;

  std::vector<const std::uint8_t*> data(l.data_shards);
  for (std::size_t j = 0; j < l.data_shards; ++j) {
    const std::size_t offset = j * l.shard_bytes;
    if (offset < frame_bytes) std::memcpy(shards[j].payload.data(), frame + offset, std::min(l.shard_bytes, frame_bytes - offset));
    data[j] = shards[j].payload.data();
  }
  std::vector<std::uint8_t*> parity(l.parity_shards);
  for (std::size_t i = 0; i < l.parity_shards; ++i) parity[i] = shards[l.data_shards + i].payload.data();
  codes_.get(l.data_shards, l.parity_shards)->encode(data, l.shard_bytes, parity);
  return shards;
}

}  // namespace mav::link_fec
