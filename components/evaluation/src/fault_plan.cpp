#include "mav_evaluation/fault_plan.hpp"

#include <cctype>
#include <charconv>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace mav::evaluation {

namespace {

double parse_number(std::string_view text, std::string_view whole, const char* what, double lo, double hi) {
  double v = 0.0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc() || end != text.data() + text.size() || !std::isfinite(v) || v < lo || v > hi) {
    std::ostringstream msg;
    msg << "fault '" << whole << "': " << what << " '" << text << "' is not a number in [" << lo << ", " << hi << "]";
    throw std::invalid_argument(msg.str());
  }
  return v;
}

bool is_name(std::string_view s) {
  if (s.empty()) return false;
  for (const char c : s) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-')) return false;
  }
  return true;
}

std::string format_s(double s) {
  std::ostringstream out;
  out << s;
  return out.str();
}

}  // namespace

std::string FaultSpec::label() const {
  std::string out = action == FaultAction::kKill ? "kill " : "stall ";
  out += is_host ? "host " + target : target;
  if (action == FaultAction::kStall) out += " " + format_s(stall_s) + " s";
  return out;
}

std::string FaultSpec::to_string() const {
  std::string out = action == FaultAction::kKill ? "kill" : "stall=" + format_s(stall_s);
  return out + ":" + (is_host ? "host=" : "") + target + "@" + format_s(at_s);
}

FaultSpec parse_fault(std::string_view text) {
  const std::string usage = " (expected <kill|stall[=S]>:<process|host=NAME>@<t_s>, e.g. kill:planner@30)";
  const std::size_t colon = text.find(':'), at = text.rfind('@');
  if (colon == std::string_view::npos || at == std::string_view::npos || at < colon) {
    throw std::invalid_argument("fault '" + std::string(text) + "': not a fault spec" + usage);
  }
  FaultSpec f;
  const std::string_view action = text.substr(0, colon);
  if (action == "kill") {
    f.action = FaultAction::kKill;
  } else if (action == "stall") {
    f.action = FaultAction::kStall;
  } else if (action.substr(0, 6) == "stall=") {
    f.action = FaultAction::kStall;
    f.stall_s = parse_number(action.substr(6), text, "stall duration", 0.1, 60.0);
  } else {
    throw std::invalid_argument("fault '" + std::string(text) + "': action '" + std::string(action) +
                                "' is not kill or stall[=S]" + usage);
  }
  std::string_view target = text.substr(colon + 1, at - colon - 1);
  if (target.substr(0, 5) == "host=") {
    f.is_host = true;
    target.remove_prefix(5);
  }
  if (!is_name(target)) {
    throw std::invalid_argument("fault '" + std::string(text) + "': target '" + std::string(target) +
                                "' is not a process or host name (letters, digits, '_', '-')" + usage);
  }
  f.target = std::string(target);
  f.at_s = parse_number(text.substr(at + 1), text, "time", 0.0, 1e5);
  return f;
}

std::vector<FaultSpec> fault_campaign_schedule(const std::vector<std::string>& components,
                                               const std::string& stall_target, const std::string& host_target,
                                               double first_at_s, double spacing_s) {
  std::vector<FaultSpec> out;
  double t = first_at_s;
  for (const std::string& c : components) {
    out.push_back({FaultAction::kKill, c, false, t, 2.0});
    t += spacing_s;
  }
  if (!stall_target.empty()) {
    out.push_back({FaultAction::kStall, stall_target, false, t, 2.0});
    t += spacing_s;
  }
  if (!host_target.empty()) out.push_back({FaultAction::kKill, host_target, true, t, 2.0});
  return out;
}

}  // namespace mav::evaluation
