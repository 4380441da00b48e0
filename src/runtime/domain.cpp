#include "cotrack/runtime/domain.hpp"

#include <cctype>
#include <charconv>
#include <cstdlib>
#include <set>

#include "cotrack/error.hpp"

namespace cotrack::runtime {
namespace {

std::uint32_t parse_domain(std::string_view text, const char* source) {
  std::string_view t = text;
  while (!t.empty() && std::isspace(static_cast<unsigned char>(t.front()))) t.remove_prefix(1);
  while (!t.empty() && std::isspace(static_cast<unsigned char>(t.back()))) t.remove_suffix(1);
  long long v = -1;
  const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
  if (t.empty() || ec != std::errc() || end != t.data() + t.size() || v < 0 || v > kMaxDomainId)
    throw InputError({source, 0, ""}, "expected a DDS domain id, an integer 0.." + std::to_string(kMaxDomainId) +
                                          ", got '" + std::string(text) + "'");
  return static_cast<std::uint32_t>(v);
}

}  // namespace

std::uint32_t resolve_domain_id(std::string_view command_line_value) {
  if (!command_line_value.empty()) return parse_domain(command_line_value, "--domain");
  const char* env = std::getenv("ROS_DOMAIN_ID");
  if (env && *env) return parse_domain(env, "ROS_DOMAIN_ID");
  return 0;
}

std::vector<int> parse_robot_list(std::string_view text, int num_robots) {
  std::vector<int> all;
  if (text.empty()) {
    for (int i = 1; i <= num_robots; ++i) all.push_back(i);
    return all;
  }
  auto fail = [&](const std::string& why) {
    throw InputError({"--robots", 0, ""}, why + " in '" + std::string(text) +
                                              "' (expected ids such as 1,3,5-8 of robots 1.." +
                                              std::to_string(num_robots) + ")");
  };
  auto number = [&](std::string_view t) {
    int v = 0;
    const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
    if (t.empty() || ec != std::errc() || end != t.data() + t.size()) fail("'" + std::string(t) + "' is not a robot id");
    if (v < 1 || v > num_robots) fail("robot " + std::to_string(v) + " is not in the scenario");
    return v;
  };
  std::set<int> ids;
  std::string_view rest = text;
  while (true) {
    const std::size_t comma = rest.find(',');
    const std::string_view item = rest.substr(0, comma);
    const std::size_t dash = item.find('-');
    if (dash == std::string_view::npos) {
      ids.insert(number(item));
    } else {
      const int a = number(item.substr(0, dash)), b = number(item.substr(dash + 1));
      if (a > b) fail("the range " + std::string(item) + " is empty");
      for (int i = a; i <= b; ++i) ids.insert(i);
    }
    if (comma == std::string_view::npos) break;
    rest.remove_prefix(comma + 1);
  }
  return {ids.begin(), ids.end()};
}

TopicNames::TopicNames(std::string robot_prefix) : prefix_(std::move(robot_prefix)) {
  bool ok = !prefix_.empty() && std::isalpha(static_cast<unsigned char>(prefix_.front()));
  for (std::size_t i = 0; ok && i < prefix_.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(prefix_[i]);
    ok = std::isalnum(c) || (c == '_' && (i == 0 || prefix_[i - 1] != '_'));
  }
  if (!ok)
    throw InputError({"--robot-prefix", 0, ""},
                     "'" + prefix_ + "' does not make ROS names: use letters, digits and single underscores, "
                     "starting with a letter (e.g. robot, tb3_)");
}

void TopicNames::bind(int robot, std::string ros_namespace, std::string cmd_vel, std::string pose) {
  if (!ros_namespace.empty() && ros_namespace.front() == '/') ros_namespace.erase(0, 1);
  bound_[robot] = {std::move(ros_namespace), std::move(cmd_vel), std::move(pose)};
}

std::string TopicNames::robot_name(int robot) const {
  if (const auto b = bound_.find(robot); b != bound_.end()) return b->second.name;
  return prefix_ + std::to_string(robot);
}
std::string TopicNames::ros_namespace(int robot) const { return "/" + robot_name(robot); }
std::string TopicNames::cmd_vel(int robot) const {
  if (const auto b = bound_.find(robot); b != bound_.end()) return b->second.cmd_vel;
  return "rt/" + robot_name(robot) + "/cmd_vel";
}
std::string TopicNames::odom(int robot) const {
  if (const auto b = bound_.find(robot); b != bound_.end()) return b->second.pose;
  return "rt/" + robot_name(robot) + "/odom";
}
std::string TopicNames::ready(int robot) const { return "rt/" + robot_name(robot) + "/cotrack/ready"; }
std::string TopicNames::started(int robot) const { return "rt/" + robot_name(robot) + "/cotrack/started"; }
std::string TopicNames::broadcast(int robot) const {
  return robot == 0 ? leader_broadcast() : "rt/" + robot_name(robot) + "/cotrack/broadcast";
}

}  // namespace cotrack::runtime
