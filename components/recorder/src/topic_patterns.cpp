#include "mav_recorder/topic_patterns.hpp"

#include <fnmatch.h>

#include <algorithm>

namespace mav::recorder {

std::string ros_topic_name(const std::string& dds_name) {
  if (dds_name.rfind("rt/", 0) == 0) return dds_name.substr(2);
  return dds_name;
}

namespace {
bool matches(const std::string& pattern, const std::string& dds_name) {
  return fnmatch(pattern.c_str(), dds_name.c_str(), 0) == 0 ||
         fnmatch(pattern.c_str(), ros_topic_name(dds_name).c_str(), 0) == 0;
}
}  // namespace

bool topic_selected(const std::vector<std::string>& patterns, const std::string& dds_name) {
  if (patterns.empty()) return true;
  return std::any_of(patterns.begin(), patterns.end(), [&](const std::string& p) { return matches(p, dds_name); });
}

std::vector<std::string> unmatched_patterns(const std::vector<std::string>& patterns,
                                            const std::vector<std::string>& topics) {
  std::vector<std::string> out;
  for (const std::string& p : patterns) {
    if (std::none_of(topics.begin(), topics.end(), [&](const std::string& t) { return matches(p, t); })) out.push_back(p);
  }
  return out;
}

std::string describe_unmatched(const std::vector<std::string>& unmatched, const std::vector<std::string>& topics) {
  std::string s = unmatched.size() == 1 ? "pattern " : "patterns ";
  for (std::size_t i = 0; i < unmatched.size(); ++i) s += (i ? ", '" : "'") + unmatched[i] + "'";
  s += unmatched.size() == 1 ? " matches no topic; " : " match no topic; ";
  if (topics.empty()) return s + "no topics present";
  std::vector<std::string> names;
  for (const std::string& t : topics) names.push_back(ros_topic_name(t));
  std::sort(names.begin(), names.end());
  s += "topics present:";
  for (const std::string& n : names) s += " " + n;
  return s;
}

}  // namespace mav::recorder
