#include "mav_runtime/link_emulation.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <vector>

namespace mav::runtime {

namespace {

constexpr double kMaxDelayMs = 10'000.0;
constexpr double kMaxRateMbps = 100'000.0;
constexpr double kMaxBurst = 1000.0;
constexpr std::size_t kMinQueueBytes = 65'536;
constexpr std::size_t kMaxQueueBytes = 1'000'000'000;

std::string format(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);  // shortest form that reads back exactly
  return std::string(buf, r.ptr);
}

std::string trim(std::string_view s) {
  const auto first = s.find_first_not_of(" \t");
  if (first == std::string_view::npos) return "";
  const auto last = s.find_last_not_of(" \t");
  return std::string(s.substr(first, last - first + 1));
}

/// "[lo, hi]", built by appending: GCC 12 warns falsely (-Wrestrict) on "[" + s + ...
std::string range_text(double lo, double hi) {
  std::string out = "[";
  out.append(format(lo)).append(", ").append(format(hi)).append("]");
  return out;
}

/// The smallest mean burst the Gilbert chain can have at this loss: its good-to-bad
/// probability loss / ((1 - loss) * burst) must not exceed 1.
double min_gilbert_burst(double loss_fraction) { return loss_fraction / (1.0 - loss_fraction); }

/// The checks shared by validate() (field names) and parse_link_spec() (spec keys).
struct Names {
  const char* loss;
  const char* burst;
  const char* delay;
  const char* jitter;
  const char* rate;
  const char* queue;
  const char* outage_at;
  const char* outage;
};
constexpr Names kFieldNames{"loss_percent", "burst",     "delay_ms",    "jitter_ms",
                            "rate_mbps",    "queue_limit_bytes", "outage_at_s", "outage_s"};
constexpr Names kSpecKeys{"loss", "burst", "delay_ms", "jitter_ms", "rate_mbps", "queue_bytes", "outage_at_s", "outage_s"};
constexpr double kMaxOutageS = 1e6;

/// Empty when valid, else what is wrong.
std::string check(const LinkEmulationOptions& o, const Names& n) {
  auto outside = [](const char* name, double v, double lo, double hi) {
    return std::string(name) + "=" + format(v) + " is outside " + range_text(lo, hi);
  };
  auto bad = [](double v, double lo, double hi) { return !(v >= lo && v <= hi); };  // NaN is bad
  if (bad(o.loss_percent, 0, 100)) return outside(n.loss, o.loss_percent, 0, 100);
  if (bad(o.burst, 1, kMaxBurst)) return outside(n.burst, o.burst, 1, kMaxBurst);
  if (bad(o.delay_ms, 0, kMaxDelayMs)) return outside(n.delay, o.delay_ms, 0, kMaxDelayMs);
  if (bad(o.jitter_ms, 0, kMaxDelayMs)) return outside(n.jitter, o.jitter_ms, 0, kMaxDelayMs);
  if (o.jitter_ms > o.delay_ms) {
    return std::string(n.jitter) + "=" + format(o.jitter_ms) + " exceeds " + n.delay + "=" + format(o.delay_ms) +
           " (the delay is uniform in [delay - jitter, delay + jitter], never negative)";
  }
  if (bad(o.rate_mbps, 0, kMaxRateMbps)) return outside(n.rate, o.rate_mbps, 0, kMaxRateMbps);
  if (o.queue_limit_bytes < kMinQueueBytes || o.queue_limit_bytes > kMaxQueueBytes) {
    return std::string(n.queue) + "=" + std::to_string(o.queue_limit_bytes) + " is outside [" +
           std::to_string(kMinQueueBytes) + ", " + std::to_string(kMaxQueueBytes) + "]";
  }
  if (bad(o.outage_at_s, 0, kMaxOutageS)) return outside(n.outage_at, o.outage_at_s, 0, kMaxOutageS);
  if (bad(o.outage_s, 0, kMaxOutageS)) return outside(n.outage, o.outage_s, 0, kMaxOutageS);
  const double loss = o.loss_percent / 100.0;
  if (o.burst > 1.0 && loss > 0.0 && loss < 1.0 && o.burst < min_gilbert_burst(loss)) {
    return std::string(n.burst) + "=" + format(o.burst) + " is too short for " + n.loss + "=" +
           format(o.loss_percent) + " (bursty loss needs " + n.burst + " >= loss / (100 - loss) = " +
           format(min_gilbert_burst(loss)) + ", or " + n.burst + "=1 for independent loss)";
  }
  return "";
}

bool parse_double(std::string_view text, double& out) {
  const char* end = text.data() + text.size();
  const auto r = std::from_chars(text.data(), end, out);
  return r.ec == std::errc() && r.ptr == end && std::isfinite(out);
}

bool parse_uint(std::string_view text, std::uint64_t& out) {
  const char* end = text.data() + text.size();
  const auto r = std::from_chars(text.data(), end, out);
  return r.ec == std::errc() && r.ptr == end;
}

}  // namespace

bool LinkEmulationOptions::enabled() const {
  return loss_percent > 0 || delay_ms > 0 || rate_mbps > 0 || outage_s > 0;
}

void LinkEmulationOptions::validate() const {
  if (const std::string problem = check(*this, kFieldNames); !problem.empty()) {
    throw std::invalid_argument("link emulation: " + problem);
  }
}

std::string link_spec_help() {
  return "'off' or comma-separated key=value items, any subset: loss=[0, 100] percent, burst=[1, 1000] "
         "datagrams (1: independent loss), delay_ms=[0, 10000], jitter_ms=[0, delay_ms], rate_mbps=[0, 100000] "
         "(0: unlimited), queue_bytes=[65536, 1000000000], seed=integer >= 0, outage_at_s=[0, 1e6] and "
         "outage_s=[0, 1e6] (the link down for outage_s from outage_at_s after its first datagram); e.g. "
         "loss=10,delay_ms=20,jitter_ms=5,rate_mbps=10,burst=3 or outage_at_s=20,outage_s=2";
}

LinkSpecError::LinkSpecError(std::string_view spec, const std::string& reason)
    : std::invalid_argument("link spec '" + std::string(spec) + "': " + reason + "; expected " + link_spec_help()),
      reason_(reason) {}

LinkEmulationOptions parse_link_spec(std::string_view spec) {
  LinkEmulationOptions o;
  const std::string whole = trim(spec);
  if (whole.empty() || whole == "off") return o;

  std::vector<std::string> seen;
  std::size_t begin = 0;
  while (begin <= whole.size()) {
    const std::size_t comma = std::min(whole.find(',', begin), whole.size());
    const std::string item = trim(std::string_view(whole).substr(begin, comma - begin));
    begin = comma + 1;
    const auto eq = item.find('=');
    if (item.empty()) throw LinkSpecError(spec, "empty item (two commas in a row, or a trailing comma)");
    if (eq == std::string::npos) throw LinkSpecError(spec, "item '" + item + "' is not key=value");
    const std::string key = trim(std::string_view(item).substr(0, eq));
    const std::string value = trim(std::string_view(item).substr(eq + 1));
    if (std::find(seen.begin(), seen.end(), key) != seen.end()) {
      throw LinkSpecError(spec, "key '" + key + "' given twice");
    }
    seen.push_back(key);

    auto number = [&](double& field) {
      if (!parse_double(value, field)) throw LinkSpecError(spec, key + "='" + value + "' is not a number");
    };
    if (key == "loss") {
      number(o.loss_percent);
    } else if (key == "burst") {
      number(o.burst);
    } else if (key == "delay_ms") {
      number(o.delay_ms);
    } else if (key == "jitter_ms") {
      number(o.jitter_ms);
    } else if (key == "rate_mbps") {
      number(o.rate_mbps);
    } else if (key == "outage_at_s") {
      number(o.outage_at_s);
    } else if (key == "outage_s") {
      number(o.outage_s);
    } else if (key == "queue_bytes" || key == "seed") {
      std::uint64_t v = 0;
      if (!parse_uint(value, v)) throw LinkSpecError(spec, key + "='" + value + "' is not an integer >= 0");
      if (key == "seed") {
        o.seed = v;
      } else {
        o.queue_limit_bytes = static_cast<std::size_t>(std::min<std::uint64_t>(v, kMaxQueueBytes + 1));
      }
    } else {
      throw LinkSpecError(spec, "unknown key '" + key + "'");
    }
  }
  if (const std::string problem = check(o, kSpecKeys); !problem.empty()) throw LinkSpecError(spec, problem);
  return o;
}

std::string to_link_spec(const LinkEmulationOptions& o) {
  if (!o.enabled()) return "off";
  const LinkEmulationOptions d;
  std::string out;
  auto add = [&](const std::string& item) { out += (out.empty() ? "" : ",") + item; };
  if (o.loss_percent != d.loss_percent) add("loss=" + format(o.loss_percent));
  if (o.burst != d.burst) add("burst=" + format(o.burst));
  if (o.delay_ms != d.delay_ms) add("delay_ms=" + format(o.delay_ms));
  if (o.jitter_ms != d.jitter_ms) add("jitter_ms=" + format(o.jitter_ms));
  if (o.rate_mbps != d.rate_mbps) add("rate_mbps=" + format(o.rate_mbps));
  if (o.queue_limit_bytes != d.queue_limit_bytes) add("queue_bytes=" + std::to_string(o.queue_limit_bytes));
  if (o.seed != d.seed) add("seed=" + std::to_string(o.seed));
  if (o.outage_at_s != d.outage_at_s) add("outage_at_s=" + format(o.outage_at_s));
  if (o.outage_s != d.outage_s) add("outage_s=" + format(o.outage_s));
  return out;
}

namespace {

double uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

}  // namespace

LinkModel::LinkModel(const LinkEmulationOptions& options)
    : options_(options), loss_rng_(options.seed), jitter_rng_(options.seed ^ 0x9E3779B97F4A7C15ULL) {
  options_.validate();
  const double loss = options_.loss_percent / 100.0;
  if (options_.burst > 1.0 && loss > 0.0 && loss < 1.0) {
    // Stationary bad-state probability p / (p + r) = loss with mean bad sojourn 1 / r = burst.
    p_bad_to_good_ = 1.0 / options_.burst;
    p_good_to_bad_ = loss * p_bad_to_good_ / (1.0 - loss);
    bad_state_ = uniform01(loss_rng_) < loss;  // start in the stationary distribution
    first_draw_ = true;
  }
}

bool LinkModel::draw_loss() {
  const double loss = options_.loss_percent / 100.0;
  if (loss <= 0.0) return false;
  if (loss >= 1.0) return true;
  if (options_.burst <= 1.0) return uniform01(loss_rng_) < loss;
  if (first_draw_) {
    first_draw_ = false;  // the first datagram sees the initial (stationary) state
  } else {
    const double u = uniform01(loss_rng_);
    bad_state_ = bad_state_ ? u >= p_bad_to_good_ : u < p_good_to_bad_;
  }
  return bad_state_;
}

LinkDecision LinkModel::on_datagram(std::int64_t now_ns, std::size_t bytes) {
  ++stats_.datagrams;
  if (!first_datagram_ns_) first_datagram_ns_ = now_ns;
  if (options_.outage_s > 0) {
    const double since_s = 1e-9 * static_cast<double>(now_ns - *first_datagram_ns_);
    if (since_s >= options_.outage_at_s && since_s < options_.outage_at_s + options_.outage_s) {
      ++stats_.outage_drops;
      return {LinkDrop::kOutage, 0};
    }
  }
  std::int64_t serialised_ns = now_ns;
  if (options_.rate_mbps > 0) {
    const double bytes_per_ns = options_.rate_mbps * 1e6 / 8.0 / 1e9;
    const double backlog_bytes = busy_until_ns_ > now_ns ? static_cast<double>(busy_until_ns_ - now_ns) * bytes_per_ns : 0.0;
    if (backlog_bytes + static_cast<double>(bytes) > static_cast<double>(options_.queue_limit_bytes)) {
      ++stats_.queue_drops;
      return {LinkDrop::kQueueFull, 0};
    }
    const std::int64_t start_ns = std::max(now_ns, busy_until_ns_);
    busy_until_ns_ = start_ns + static_cast<std::int64_t>(std::llround(static_cast<double>(bytes) / bytes_per_ns));
    serialised_ns = busy_until_ns_;
  }
  if (draw_loss()) {
    ++stats_.lost;
    return {LinkDrop::kLoss, 0};
  }
  double delay_ms = options_.delay_ms;
  if (options_.jitter_ms > 0) delay_ms += (2.0 * uniform01(jitter_rng_) - 1.0) * options_.jitter_ms;
  std::int64_t leave_ns = serialised_ns + static_cast<std::int64_t>(std::llround(delay_ms * 1e6));
  if (any_sent_) leave_ns = std::max(leave_ns, last_leave_ns_);  // in order, as on one radio link
  any_sent_ = true;
  last_leave_ns_ = leave_ns;
  stats_.bytes_delivered += bytes;
  return {LinkDrop::kNone, leave_ns};
}

}  // namespace mav::runtime
