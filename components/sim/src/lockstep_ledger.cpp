#include "mav_sim/lockstep_ledger.hpp"

#include <algorithm>
#include <iomanip>
#include <sstream>

namespace mav::sim {

LockstepLedger::LockstepLedger(std::vector<std::string> members, std::string coordinator_name)
    : members_(std::move(members)), coordinator_name_(std::move(coordinator_name)) {
  for (const std::string& m : members_) books_[m];
  books_[coordinator_name_].heard = true;
}

void LockstepLedger::merge(Book& book, const LedgerEntry& entry) {
  book.heard = true;
  book.tick_ns = std::max(book.tick_ns, entry.tick_ns);
  const auto merge_counts = [](std::map<std::string, LedgerTopicCount>& into, const std::vector<LedgerTopicCount>& from) {
    for (const LedgerTopicCount& c : from) {
      auto [it, fresh] = into.try_emplace(c.topic, c);
      if (fresh) continue;
      // Counts only grow; the matched count is the newest report's only if it is also the newest
      // count (an older ack overtaken by a newer one must not bring back an old match count).
      if (c.count >= it->second.count) it->second.matched = c.matched;
      it->second.count = std::max(it->second.count, c.count);
    }
  };
  merge_counts(book.sent, entry.sent);
  merge_counts(book.received, entry.received);
}

bool LockstepLedger::update(const std::string& component, const LedgerEntry& entry) {
  if (component == coordinator_name_) return false;
  auto it = books_.find(component);
  if (it == books_.end()) return false;
  merge(it->second, entry);
  return true;
}

void LockstepLedger::set_coordinator(const LedgerEntry& entry) {
  Book& own = books_[coordinator_name_];
  own = Book{};
  merge(own, entry);
}

std::string LockstepLedger::waiting_for(std::int64_t tick_ns) const {
  std::string unheard, late;
  for (const std::string& m : members_) {
    const Book& b = books_.at(m);
    if (!b.heard) unheard += (unheard.empty() ? "" : ", ") + m;
    else if (tick_ns >= 0 && b.tick_ns < tick_ns) late += (late.empty() ? "" : ", ") + m;
  }
  if (!unheard.empty()) return "no acknowledgement yet from " + unheard;

  // Per topic: who writes it (and how much in all), who reads it.
  struct TopicBook {
    std::uint64_t written = 0;
    std::vector<std::pair<std::string, const LedgerTopicCount*>> writers, readers;
  };
  std::map<std::string, TopicBook> topics;
  for (const auto& [name, b] : books_) {
    for (const auto& [topic, c] : b.sent) {
      topics[topic].written += c.count;
      topics[topic].writers.emplace_back(name, &c);
    }
    for (const auto& [topic, c] : b.received) topics[topic].readers.emplace_back(name, &c);
  }
  for (const auto& [topic, t] : topics) {
    if (t.writers.empty() || t.readers.empty()) continue;  // no one in the lockstep on one side
    for (const auto& [name, c] : t.writers) {
      if (c->matched < t.readers.size())
        return name + "'s writer on " + topic + " matched " + std::to_string(c->matched) + " of " +
               std::to_string(t.readers.size()) + " readers";
    }
    for (const auto& [name, c] : t.readers) {
      if (c->matched < t.writers.size())
        return name + "'s reader on " + topic + " matched " + std::to_string(c->matched) + " of " +
               std::to_string(t.writers.size()) + " writers";
      // More than written is fine: a tool outside the lockstep may write on the topic too.
      if (c->count < t.written)
        return name + " to take " + std::to_string(t.written - c->count) + " sample(s) on " + topic;
    }
  }
  if (!late.empty()) {
    std::ostringstream out;
    out << late << " to finish t = " << std::fixed << std::setprecision(3) << 1e-9 * static_cast<double>(tick_ns) << " s";
    return out.str();
  }
  return {};
}

}  // namespace mav::sim
