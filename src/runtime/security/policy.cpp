#include "cotrack/runtime/security/policy.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <set>

#include "cotrack/error.hpp"
#include "cotrack/runtime/ros_bindings.hpp"

namespace cotrack::runtime::security {
namespace {

void tidy(std::vector<std::string>& v) {
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
}

Grant tidy(Grant g) {
  tidy(g.publish);
  tidy(g.subscribe);
  return g;
}

/// Every topic of the fleet an observer may read: what `cotrack launch --mcap` records and more.
std::vector<std::string> everything(const Scenario& s, const TopicNames& t) {
  std::vector<std::string> v{TopicNames::leader_broadcast(), TopicNames::leader_odom(), TopicNames::origin(),
                             TopicNames::clock(), TopicNames::tf(), TopicNames::tf_static()};
  for (int i = 1; i <= s.num_robots(); ++i)
    v.insert(v.end(), {t.cmd_vel(i), t.odom(i), t.broadcast(i), t.ready(i), t.started(i)});
  return v;
}

void add_discovery(Grant& g) {
  g.publish.push_back(TopicNames::discovery());
  g.subscribe.push_back(TopicNames::discovery());
}

std::string topics_xml(const char* kind, const std::vector<std::string>& topics) {
  if (topics.empty()) return "";
  std::string out = fmt::format("          <{}>\n            <topics>\n", kind);
  for (const std::string& t : topics) out += fmt::format("              <topic>{}</topic>\n", xml_escape(t));
  return out + fmt::format("            </topics>\n          </{}>\n", kind);
}

std::string trimmed(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  return std::string(s);
}

std::string xml_unescape(std::string_view s) {
  std::string out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] != '&') {
      out += s[i];
      continue;
    }
    static constexpr std::pair<const char*, char> kEntities[] = {
        {"&amp;", '&'}, {"&lt;", '<'}, {"&gt;", '>'}, {"&quot;", '"'}, {"&apos;", '\''}};
    bool done = false;
    for (const auto& [e, c] : kEntities)
      if (s.substr(i).starts_with(e)) {
        out += c;
        i += std::string_view(e).size() - 1;
        done = true;
        break;
      }
    if (!done) out += '&';
  }
  return out;
}

}  // namespace

bool is_valid_enclave(std::string_view name) {
  if (name == "/") return true;
  if (name.empty() || name.front() != '/' || name.back() == '/') return false;
  std::size_t i = 1;
  while (i <= name.size()) {
    const std::size_t slash = std::min(name.find('/', i), name.size());
    const std::string_view token = name.substr(i, slash - i);
    if (token.empty() || std::isdigit(static_cast<unsigned char>(token.front()))) return false;
    for (std::size_t k = 0; k < token.size(); ++k) {
      const unsigned char c = static_cast<unsigned char>(token[k]);
      if (!(std::isalnum(c) || c == '_') || (c == '_' && k > 0 && token[k - 1] == '_')) return false;
    }
    i = slash + 1;
  }
  return true;
}

std::string robot_enclave(const TopicNames& topics, int robot) { return "/cotrack/" + topics.robot_name(robot); }

std::string host_enclave(const TopicNames& topics, int first, int last) {
  if (first == last) return robot_enclave(topics, first);
  return fmt::format("/cotrack/{}_to_{}", topics.robot_name(first), last);
}

Grant robot_grant(const Scenario& s, const TopicNames& t, int robot) {
  Grant g{robot_enclave(t, robot),
          {t.broadcast(robot), t.cmd_vel(robot), t.ready(robot), t.started(robot), TopicNames::tf_static()},
          {t.odom(robot), TopicNames::origin(), TopicNames::clock()}};
  for (const InNeighbour& nb : s.graph.in_neighbours(robot)) g.subscribe.push_back(t.broadcast(nb.j));
  add_discovery(g);
  return tidy(std::move(g));
}

Grant union_grant(std::string enclave, const std::vector<Grant>& parts) {
  Grant g{std::move(enclave), {}, {}};
  for (const Grant& p : parts) {
    g.publish.insert(g.publish.end(), p.publish.begin(), p.publish.end());
    g.subscribe.insert(g.subscribe.end(), p.subscribe.begin(), p.subscribe.end());
  }
  return tidy(std::move(g));
}

std::vector<Grant> fleet_grants(const Scenario& s, const PolicyOptions& o) {
  // The robots' own names and topics (runtime.ros, robots[].ros): a robot bound to namespace
  // tb3_0 is enclave /cotrack/tb3_0 and is granted the topics it is bound to.
  const TopicNames t = resolve_ros_bindings(s, {o.robot_prefix}).topics();
  const int n = s.num_robots();
  if (o.nodes_per_process < 1)
    throw InputError({"--nodes-per-process", 0, ""}, "expected a number of robots per node process, 1 or more");
  std::vector<Grant> out;
  std::vector<Grant> robots;
  for (int i = 1; i <= n; ++i) robots.push_back(robot_grant(s, t, i));
  out = robots;
  if (o.nodes_per_process > 1)
    for (int first = 1; first <= n; first += o.nodes_per_process) {
      const int last = std::min(n, first + o.nodes_per_process - 1);
      if (first == last) continue;  // a host of one robot is that robot's enclave
      out.push_back(union_grant(host_enclave(t, first, last),
                                std::vector<Grant>(robots.begin() + (first - 1), robots.begin() + last)));
    }

  Grant leader{kLeaderEnclave,
               {TopicNames::leader_broadcast(), TopicNames::leader_odom(), TopicNames::origin(), TopicNames::tf()},
               {TopicNames::clock()}};
  Grant plant{kPlantEnclave, {TopicNames::clock(), TopicNames::tf()}, {TopicNames::origin()}};
  // The launch records the odometry and waits for the nodes' announcements; it also hosts
  // --mcap's recorder, and Cyclone gives a process one identity: it reads what an observer reads.
  Grant launch{kLaunchEnclave, {}, everything(s, t)};
  for (int i = 1; i <= n; ++i) {
    plant.publish.push_back(t.odom(i));
    plant.subscribe.insert(plant.subscribe.end(), {t.cmd_vel(i), t.ready(i)});
  }
  for (Grant* g : {&leader, &plant, &launch}) {
    add_discovery(*g);
    out.push_back(tidy(std::move(*g)));
  }
  for (const char* observer : {kRecorderEnclave, kViewEnclave, kMonitorEnclave}) {
    Grant g{observer, {}, everything(s, t)};
    add_discovery(g);
    out.push_back(tidy(std::move(g)));
  }
  return out;
}

std::string governance_xml(bool sign_only) {
  const char* protection = sign_only ? "SIGN" : "ENCRYPT";
  return fmt::format(
      R"(<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
    xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains>
        <id_range>
          <min>{0}</min>
          <max>{1}</max>
        </id_range>
      </domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>{2}</discovery_protection_kind>
      <liveliness_protection_kind>{2}</liveliness_protection_kind>
      <rtps_protection_kind>SIGN</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>{2}</metadata_protection_kind>
          <data_protection_kind>{2}</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
)",
      kFirstDomain, kLastDomain, protection);
}

std::string permissions_xml(const Grant& g, std::string_view not_before, std::string_view not_after) {
  const std::string name = xml_escape(g.enclave);
  std::string rules = topics_xml("publish", g.publish) + topics_xml("subscribe", g.subscribe);
  return fmt::format(
      R"(<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
    xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="{0}">
      <subject_name>CN={0}</subject_name>
      <validity>
        <not_before>{1}</not_before>
        <not_after>{2}</not_after>
      </validity>
      <allow_rule>
        <domains>
          <id_range>
            <min>{3}</min>
            <max>{4}</max>
          </id_range>
        </domains>
{5}      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
)",
      name, not_before, not_after, kFirstDomain, kLastDomain, rules);
}

std::string_view xml_element(std::string_view xml, std::string_view tag, std::size_t from, std::size_t* end) {
  const std::string open = "<" + std::string(tag), close = "</" + std::string(tag) + ">";
  std::size_t at = from;
  while ((at = xml.find(open, at)) != std::string_view::npos) {
    const std::size_t after = at + open.size();
    if (after < xml.size() && (xml[after] == '>' || std::isspace(static_cast<unsigned char>(xml[after])))) break;
    at = after;
  }
  if (at == std::string_view::npos) return {};
  const std::size_t body = xml.find('>', at);
  if (body == std::string_view::npos) return {};
  const std::size_t stop = xml.find(close, body + 1);
  if (stop == std::string_view::npos) return {};
  if (end) *end = stop + close.size();
  return xml.substr(body + 1, stop - body - 1);
}

Grant grant_of_permissions_xml(std::string_view xml, const std::string& source) {
  auto fail = [&](const std::string& why) { throw InputError({source, 0, ""}, why); };
  const std::size_t at = xml.find("<grant ");
  if (at == std::string_view::npos) fail("no <grant> in the permissions document");
  const std::size_t q = xml.find("name=\"", at);
  const std::size_t qe = q == std::string_view::npos ? q : xml.find('"', q + 6);
  if (qe == std::string_view::npos) fail("the <grant> has no name");
  Grant g{xml_unescape(xml.substr(q + 6, qe - q - 6)), {}, {}};
  const std::string_view grant = xml_element(xml, "grant", at);
  if (grant.empty()) fail("the <grant> is not closed");
  std::size_t pos = 0, end = 0;
  for (std::string_view rule; !(rule = xml_element(grant, "allow_rule", pos, &end)).empty(); pos = end) {
    for (const char* kind : {"publish", "subscribe"}) {
      std::size_t p = 0, e = 0;
      for (std::string_view part; !(part = xml_element(rule, kind, p, &e)).empty(); p = e) {
        std::size_t tp = 0, te = 0;
        for (std::string_view topic; !(topic = xml_element(part, "topic", tp, &te)).empty(); tp = te)
          (kind[0] == 'p' ? g.publish : g.subscribe).push_back(xml_unescape(trimmed(topic)));
      }
    }
  }
  return tidy(std::move(g));
}

std::string xml_escape(std::string_view text) {
  std::string out;
  for (const char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default: out += c;
    }
  }
  return out;
}

}  // namespace cotrack::runtime::security
