#pragma once
// The viewer's decimator: per key (a channel, a stream) only the newest value waits; an older
// one not yet taken is replaced and counted. A consumer slower than its producer (a client on a
// slow link, an encoder at the page rate behind a 200 Hz stream) therefore holds at most one
// value per key, never a queue that grows without end, and always gets the latest state.
// Thread-safe: producers offer from their threads, one consumer takes.
#include <cstdint>
#include <map>
#include <mutex>
#include <optional>
#include <utility>
#include <vector>

namespace mav::viewer {

template <class Key, class Value>
class NewestPerKey {
 public:
  /// Keeps `value` as the key's newest; true when it replaced one that was never taken.
  bool offer(const Key& key, Value value) {
    std::lock_guard<std::mutex> lock(mutex_);
    ++offered_;
    auto [it, inserted] = pending_.insert_or_assign(key, std::move(value));
    if (!inserted) ++replaced_;
    return !inserted;
  }
  /// The newest value of every key that has one, in key order; the table is left empty.
  std::vector<std::pair<Key, Value>> take_all() {
    std::map<Key, Value> out;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      out.swap(pending_);
    }
    std::vector<std::pair<Key, Value>> list;
    list.reserve(out.size());
    for (auto& [k, v] : out) list.emplace_back(k, std::move(v));
    return list;
  }
  /// The newest value of one key, removed from the table; nullopt when none waits.
  std::optional<Value> take(const Key& key) {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = pending_.find(key);
    if (it == pending_.end()) return std::nullopt;
    Value v = std::move(it->second);
    pending_.erase(it);
    return v;
  }
  std::size_t pending() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return pending_.size();
  }
  /// Values offered so far, and how many of them were replaced before being taken (dropped).
  std::uint64_t offered() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return offered_;
  }
  std::uint64_t replaced() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return replaced_;
  }

 private:
  mutable std::mutex mutex_;
  std::map<Key, Value> pending_;
  std::uint64_t offered_ = 0;
  std::uint64_t replaced_ = 0;
};

/// The newest sample of one stream with a sequence number (+1 per sample, 0 = none yet), so a
/// reader at its own rate can tell whether anything new arrived since it last looked.
template <class T>
class LatestSample {
 public:
  void put(T value) {
    std::lock_guard<std::mutex> lock(mutex_);
    value_ = std::move(value);
    ++seq_;
  }
  /// The sample if it is newer than `seen_seq` (which is updated), else nullopt.
  std::optional<T> take_newer(std::uint64_t& seen_seq) const {
    std::lock_guard<std::mutex> lock(mutex_);
    if (seq_ == seen_seq || !value_) return std::nullopt;
    seen_seq = seq_;
    return value_;
  }
  /// The newest sample and its sequence number, whatever was seen before.
  std::pair<std::optional<T>, std::uint64_t> snapshot() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return {value_, seq_};
  }
  /// The newest sample whatever was seen before.
  std::optional<T> get() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return value_;
  }
  std::uint64_t seq() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return seq_;
  }

 private:
  mutable std::mutex mutex_;
  std::optional<T> value_;
  std::uint64_t seq_ = 0;
};

}  // namespace mav::viewer
