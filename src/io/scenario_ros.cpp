#include "scenario_ros.hpp"

#include "cotrack/io/ros_names.hpp"
#include "message_text.hpp"

namespace cotrack::io_internal {
namespace {

std::string name_of(const Reader& r, const YAML::Node& node, const std::string& key, RosBindingSpec& spec,
                    const std::string& short_key, std::string (*problem)(std::string_view), const char* what) {
  const std::string name = r.text(node, key);
  if (const std::string why = problem(name); !why.empty())
    r.fail(key, node, in_quotes(name) + " is not a " + what + ": " + why);
  spec.written_at.emplace_back(short_key, r.at(key, node));
  return name;
}

/// The keys robots and the fleet share: cmd_vel, pose, base_frame.
void read_shared(const Reader& r, const YAML::Node& node, const std::string& key, RosBindingSpec& spec) {
  if (const YAML::Node c = node["cmd_vel"]; r.optional_map(c, key + ".cmd_vel")) {
    if (c["topic"].IsDefined())
      spec.cmd_vel_topic = name_of(r, c["topic"], key + ".cmd_vel.topic", spec, "cmd_vel.topic", ros_topic_problem,
                                   "ROS 2 topic name");
    if (c["type"].IsDefined()) {
      const std::string t = r.text(c["type"], key + ".cmd_vel.type");
      if (t != "twist" && t != "twist-stamped")
        r.fail(key + ".cmd_vel.type", c["type"],
               "unknown cmd_vel type " + in_quotes(t) + suggestion(t, {"twist", "twist-stamped"}) +
                   "; expected twist (geometry_msgs/Twist) or twist-stamped (geometry_msgs/TwistStamped)");
      spec.cmd_vel_type = t;
    }
  }
  if (const YAML::Node p = node["pose"]; r.optional_map(p, key + ".pose")) {
    if (p["source"].IsDefined()) {
      const std::string s = r.text(p["source"], key + ".pose.source");
      if (s != "odom" && s != "world" && s != "pose")
        r.fail(key + ".pose.source", p["source"],
               "unknown pose source " + in_quotes(s) + suggestion(s, {"odom", "world", "pose"}) +
                   "; expected odom (nav_msgs/Odometry in the base's odom frame, REP 105), world "
                   "(nav_msgs/Odometry already in the world frame) or pose (geometry_msgs/PoseStamped "
                   "in the world frame, e.g. motion capture)");
      spec.pose_source = s;
    }
    if (p["topic"].IsDefined())
      spec.pose_topic = name_of(r, p["topic"], key + ".pose.topic", spec, "pose.topic", ros_topic_problem,
                                "ROS 2 topic name");
    if (p["frame"].IsDefined())
      spec.pose_frame = name_of(r, p["frame"], key + ".pose.frame", spec, "pose.frame", tf_frame_problem, "TF frame id");
  }
  if (node["base_frame"].IsDefined())
    spec.base_frame = name_of(r, node["base_frame"], key + ".base_frame", spec, "base_frame", tf_frame_problem,
                              "TF frame id");
}

}  // namespace

RosFleetSpec read_ros_fleet(const Reader& r, const YAML::Node& node) {
  RosFleetSpec fleet;
  const std::string key = "runtime.ros";
  if (!r.optional_map(node, key)) return fleet;
  if (node["distro"].IsDefined()) {
    const std::string d = r.text(node["distro"], key + ".distro");
    if (d != "jazzy" && d != "humble")
      r.fail(key + ".distro", node["distro"],
             "unknown ROS 2 distribution " + in_quotes(d) + suggestion(d, {"jazzy", "humble"}) +
                 "; expected jazzy or humble");
    fleet.distro = d;
    fleet.distro_at = r.at(key + ".distro", node["distro"]);
  }
  read_shared(r, node, key, fleet.defaults);
  fleet.defaults.written_at.emplace_back("", r.at(key, node));
  return fleet;
}

RosBindingSpec read_ros_robot(const Reader& r, const YAML::Node& node, const std::string& key) {
  RosBindingSpec spec;
  if (!r.optional_map(node, key)) return spec;
  if (node["namespace"].IsDefined())
    spec.ros_namespace = name_of(r, node["namespace"], key + ".namespace", spec, "namespace", ros_namespace_problem,
                                 "ROS 2 namespace");
  read_shared(r, node, key, spec);
  if (node["odom_origin"].IsDefined()) {
    spec.odom_origin = r.pose(node["odom_origin"], key + ".odom_origin");
    spec.written_at.emplace_back("odom_origin", r.at(key + ".odom_origin", node["odom_origin"]));
  }
  spec.written_at.emplace_back("", r.at(key, node));
  return spec;
}

}  // namespace cotrack::io_internal
