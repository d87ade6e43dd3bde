#pragma once
// Who may publish and subscribe what, and how each topic is protected on the wire: the ONE table
// the permissions documents, the governance document, the tests and the docs are made from.
//
// Topics are DDS names ("rt/mav1/plan/trajectory"); patterns are fnmatch(3) expressions as the
// DDS Security builtin plugins match them ('*' matches any characters, '/' included), with the
// vehicle id as '*' so one set of documents serves every vehicle namespace.
//
// The host lists follow deploy/all_in_one.yaml (which component runs on which host) and each
// node's make_publisher / make_subscriber calls (components/*/node, runtime's heartbeat, clock
// and lockstep endpoints). The point of the split (seed Sec. III: perception and planning run
// on the base station, the vehicle flies what it is sent): a compromised or spoofed vehicle
// cannot inject trajectories, and the base station cannot command attitudes directly.
#include <string>
#include <string_view>
#include <vector>

namespace mav::security {

/// What one host's participants may publish and subscribe (everything else is denied).
struct HostAccess {
  std::string_view host;                    // deploy host name: the folder of its credentials
  std::string_view components;              // what runs there (documentation only)
  std::vector<std::string_view> publish;    // topic patterns
  std::vector<std::string_view> subscribe;  // topic patterns
};

/// DDS Security protection kinds (governance document), as the builtin plugins apply them.
enum class Protection { kNone, kSign, kEncrypt };

/// "NONE" | "SIGN" | "ENCRYPT": the governance document's spelling.
std::string_view to_string(Protection protection);
/// Inverse of to_string; throws std::invalid_argument naming the allowed values.
Protection parse_protection(std::string_view text);

/// How the topics matching one expression travel: the first matching rule applies.
struct TopicProtectionRule {
  std::string_view topic_expression;
  Protection data;      // payload: SIGN = authenticated (GMAC), ENCRYPT = AES-GCM
  Protection metadata;  // the submessages (heartbeats, acks): SIGN keeps them unforgeable
  std::string_view why;
};

/// Every host: vehicle, base_station, sim, and observer (listens to everything, publishes nothing).
const std::vector<HostAccess>& host_access_table();
/// The host's row, or nullptr for a host the table does not know.
const HostAccess* find_host_access(std::string_view host);
/// "vehicle|base_station|sim|observer" (table order), for messages.
std::string known_host_names();

/// In document order: every flight stream ENCRYPT (data and metadata), the simulator's own
/// streams (rt/clock, rt/*/sim/*: the clock, ground truth, true depth, lockstep acknowledgements,
/// pilot events, which no real vehicle has) with `simulation_topics`, and a catch-all "*"
/// (ENCRYPT) last, so a topic added later is confidential until classified. Access control
/// applies to every rule: only authenticated hosts with the grant read or write any topic.
std::vector<TopicProtectionRule> topic_protection_rules(Protection simulation_topics = Protection::kNone,
                                                       Protection flight_metadata = Protection::kEncrypt);
/// The rule that applies to `topic` (the catch-all when nothing else matches).
TopicProtectionRule protection_for(std::string_view topic, Protection simulation_topics = Protection::kNone,
                                   Protection flight_metadata = Protection::kEncrypt);

/// fnmatch(3) without FNM_PATHNAME, as the builtin access-control plugin matches topic names.
bool topic_matches(std::string_view pattern, std::string_view topic);
/// Whether `host`'s permissions allow publishing / subscribing `topic` (false for unknown hosts).
bool may_publish(std::string_view host, std::string_view topic);
bool may_subscribe(std::string_view host, std::string_view topic);

}  // namespace mav::security
