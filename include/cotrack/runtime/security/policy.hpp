#pragma once
// What each cotrack process may publish and subscribe under DDS Security, derived from the
// scenario's graph (least privilege), and the DDS Security documents that say so: the
// governance and the per-enclave permissions, as SROS2 writes them (sros2's
// policy/defaults/dds/governance.xml and templates/dds/permissions.xsl). Pure: no files, no
// openssl (runtime/security/keystore.hpp signs and writes them).
//
// Enclaves (ROS 2's name for a participant's security identity; its certificate's CN):
//   /cotrack/<ns>            robot I's node, ns its ROS namespace (TopicNames::robot_name: robotI)
//   /cotrack/<ns_a>_to_<b>   a node process hosting robots a..b (cotrack launch --nodes-per-process):
//                            the union of their grants, one participant, one identity
//   /cotrack/leader, /cotrack/plant
//   /cotrack/launch, /cotrack/recorder, /cotrack/view, /cotrack/monitor   read-only observers
//                            (the launch hosts --mcap's recorder: one process, one identity)
//
// Every enclave may also publish and subscribe ros_discovery_info, as SROS2 grants it: a
// topic shared by every participant, on which whoever may publish can claim any node.

#include <string>
#include <string_view>
#include <vector>

#include "cotrack/runtime/domain.hpp"
#include "cotrack/sim/scenario.hpp"

namespace cotrack::runtime::security {

/// What one enclave may do: DDS topic names (rt/…), sorted, each once.
struct Grant {
  std::string enclave;
  std::vector<std::string> publish;
  std::vector<std::string> subscribe;
  bool operator==(const Grant&) const = default;
};

/// How a keystore is laid out for a fleet.
struct PolicyOptions {
  std::string robot_prefix = "robot";
  /// > 1: also the host enclaves of `cotrack launch --nodes-per-process M`.
  int nodes_per_process = 1;
};

/// The DDS domains a keystore's governance and permissions cover: 0..230, every id Cyclone's
/// access control accepts (its parser refuses a domain id above 230, so cotrack's 231 and 232
/// cannot be secured). SROS2 writes only ROS_DOMAIN_ID's; a range lets one keystore serve
/// every domain, the tests' 120..229 too.
inline constexpr int kFirstDomain = 0;
inline constexpr int kLastDomain = 230;

inline constexpr const char* kLeaderEnclave = "/cotrack/leader";
inline constexpr const char* kPlantEnclave = "/cotrack/plant";
inline constexpr const char* kLaunchEnclave = "/cotrack/launch";
inline constexpr const char* kRecorderEnclave = "/cotrack/recorder";
inline constexpr const char* kViewEnclave = "/cotrack/view";
inline constexpr const char* kMonitorEnclave = "/cotrack/monitor";

/// A ROS 2 enclave name: '/' then tokens of letters, digits and single underscores, not
/// starting with a digit, separated by single '/' (rcl's namespace rules); "/" itself is valid.
bool is_valid_enclave(std::string_view name);

/// Robot `robot`'s node: /cotrack/<its ROS namespace>.
std::string robot_enclave(const TopicNames& topics, int robot);
/// A node process hosting robots first..last: robot_enclave(first) alone, else
/// /cotrack/<ns of first>_to_<last>.
std::string host_enclave(const TopicNames& topics, int first, int last);

/// The grants of robot I's node (its own broadcast, cmd_vel, ready and started, /tf_static;
/// its odometry, its in-neighbours' broadcasts — the leader's when pinned — the origin, the
/// clock).
Grant robot_grant(const Scenario& s, const TopicNames& topics, int robot);
/// The union of several robots' grants under one enclave name.
Grant union_grant(std::string enclave, const std::vector<Grant>& parts);

/// Every enclave of a fleet: the robots (and hosts), leader, plant, launch, recorder, view,
/// monitor, in that order.
std::vector<Grant> fleet_grants(const Scenario& s, const PolicyOptions& options);

/// governance.xml: no unauthenticated participant, join access control, read and write access
/// control on every topic; discovery, liveliness, metadata and data encrypted (ENCRYPT), or
/// only signed (SIGN) with `sign_only`; RTPS messages signed.
std::string governance_xml(bool sign_only);

/// permissions.xml of one enclave: a grant named after it, subject CN=<enclave>, valid
/// not_before..not_after (ISO 8601, e.g. 2026-12-21T00:00:00), an allow rule with its topics
/// on kFirstDomain..kLastDomain, default DENY.
std::string permissions_xml(const Grant& grant, std::string_view not_before, std::string_view not_after);

/// The grant a permissions document holds (its first grant's name, and the topics of its
/// allow rules). InputError naming `source` when it is not such a document.
Grant grant_of_permissions_xml(std::string_view xml, const std::string& source);

/// The text between <tag> and </tag> of the first such element from `from` (no nesting of the
/// same tag), or nothing; `*end` is set past its closing tag.
std::string_view xml_element(std::string_view xml, std::string_view tag, std::size_t from = 0, std::size_t* end = nullptr);

/// Escapes &, <, >, " and ' for XML text.
std::string xml_escape(std::string_view text);

}  // namespace cotrack::runtime::security
