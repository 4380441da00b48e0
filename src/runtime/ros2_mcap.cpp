#include "cotrack/runtime/ros2_mcap.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <functional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string_view>

#include "cotrack/ros2_msg_files.hpp"

namespace cotrack::runtime {
namespace {

/// The .msg text of each type a recording can hold, by its short name `pkg/Type`. ROS 2's own
/// types are given by their fields, with the package on every field type so that no name
/// depends on the package it is read in.
const std::map<std::string, std::string, std::less<>>& msg_files() {
  static const std::map<std::string, std::string, std::less<>> files{
      {"builtin_interfaces/Time", "int32 sec\nuint32 nanosec\n"},
      {"std_msgs/Header", "builtin_interfaces/Time stamp\nstring frame_id\n"},
      {"geometry_msgs/Vector3", "float64 x\nfloat64 y\nfloat64 z\n"},
      {"geometry_msgs/Point", "float64 x\nfloat64 y\nfloat64 z\n"},
      {"geometry_msgs/Quaternion", "float64 x 0\nfloat64 y 0\nfloat64 z 0\nfloat64 w 1\n"},
      {"geometry_msgs/Pose", "geometry_msgs/Point position\ngeometry_msgs/Quaternion orientation\n"},
      {"geometry_msgs/PoseStamped", "std_msgs/Header header\ngeometry_msgs/Pose pose\n"},
      {"geometry_msgs/PoseWithCovariance", "geometry_msgs/Pose pose\nfloat64[36] covariance\n"},
      {"geometry_msgs/Twist", "geometry_msgs/Vector3 linear\ngeometry_msgs/Vector3 angular\n"},
      {"geometry_msgs/TwistWithCovariance", "geometry_msgs/Twist twist\nfloat64[36] covariance\n"},
      {"geometry_msgs/TwistStamped", "std_msgs/Header header\ngeometry_msgs/Twist twist\n"},
      {"nav_msgs/Odometry",
       "std_msgs/Header header\nstring child_frame_id\ngeometry_msgs/PoseWithCovariance pose\n"
       "geometry_msgs/TwistWithCovariance twist\n"},
      {"rosgraph_msgs/Clock", "builtin_interfaces/Time clock\n"},
      {"geometry_msgs/Transform", "geometry_msgs/Vector3 translation\ngeometry_msgs/Quaternion rotation\n"},
      {"geometry_msgs/TransformStamped",
       "std_msgs/Header header\nstring child_frame_id\ngeometry_msgs/Transform transform\n"},
      {"tf2_msgs/TFMessage", "geometry_msgs/TransformStamped[] transforms\n"},
      {"cotrack_msgs/Broadcast", std::string(embedded::kBroadcastMsg)},
      {"cotrack_msgs/Ready", std::string(embedded::kReadyMsg)},
      {"cotrack_msgs/Origin", std::string(embedded::kOriginMsg)},
  };
  return files;
}

const std::set<std::string, std::less<>>& primitive_types() {
  static const std::set<std::string, std::less<>> p{"bool",  "byte",   "char",  "float32", "float64",
                                                    "int8",  "uint8",  "int16", "uint16",  "int32",
                                                    "uint32", "int64", "uint64", "string", "wstring"};
  return p;
}

/// The types a .msg text uses, `pkg/Type`, in name order: each field line's first word without
/// its array brackets (or a string bound), qualified by `package` when it names none. Comment
/// lines, blank lines and constants of primitive types contribute nothing.
std::set<std::string> dependencies(const std::string& text, const std::string& package) {
  std::set<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    line = line.substr(0, line.find('#'));
    std::istringstream words(line);
    std::string type;
    if (!(words >> type)) continue;
    type = type.substr(0, type.find_first_of("[<"));
    if (primitive_types().count(type)) continue;
    out.insert(type.find('/') == std::string::npos ? package + "/" + type : type);
  }
  return out;
}

/// "nav_msgs/msg/Odometry" → "nav_msgs/Odometry"; a short name is returned as it is.
std::string short_name(const std::string& ros_type) {
  const auto first = ros_type.find('/');
  const auto last = ros_type.rfind('/');
  if (first == std::string::npos || first == last) return ros_type;
  return ros_type.substr(0, first) + ros_type.substr(last);
}

const std::string& msg_file(const std::string& name) {
  const auto it = msg_files().find(name);
  if (it == msg_files().end()) throw std::invalid_argument("no .msg definition for " + name);
  return it->second;
}

std::string package_of(const std::string& name) { return name.substr(0, name.find('/')); }

}  // namespace

template <>
const char* ros_type_name<wire::Header>() noexcept { return "std_msgs/msg/Header"; }
template <>
const char* ros_type_name<wire::Twist>() noexcept { return "geometry_msgs/msg/Twist"; }
template <>
const char* ros_type_name<wire::TwistStamped>() noexcept { return "geometry_msgs/msg/TwistStamped"; }
template <>
const char* ros_type_name<wire::Odometry>() noexcept { return "nav_msgs/msg/Odometry"; }
template <>
const char* ros_type_name<wire::Clock>() noexcept { return "rosgraph_msgs/msg/Clock"; }
template <>
const char* ros_type_name<wire::TFMessage>() noexcept { return "tf2_msgs/msg/TFMessage"; }
template <>
const char* ros_type_name<wire::Broadcast>() noexcept { return "cotrack_msgs/msg/Broadcast"; }
template <>
const char* ros_type_name<wire::Ready>() noexcept { return "cotrack_msgs/msg/Ready"; }
template <>
const char* ros_type_name<wire::Origin>() noexcept { return "cotrack_msgs/msg/Origin"; }
template <>
const char* ros_type_name<wire::PoseStamped>() noexcept { return "geometry_msgs/msg/PoseStamped"; }

std::string ros2msg_definition(const std::string& ros_type) {
  // The root's text, then each type it uses not written yet, depth first, a type's own
  // dependencies after it (rosbag2's order: a set per type, so name order at each level).
  const std::string root = short_name(ros_type);
  std::set<std::string> written{root};
  std::function<std::string(const std::string&)> with_dependencies = [&](const std::string& name) {
    std::string text = msg_file(name);
    for (const std::string& dep : dependencies(text, package_of(name))) {
      if (!written.insert(dep).second) continue;
      text += "\n" + std::string(80, '=') + "\nMSG: " + dep + "\n";
      text += with_dependencies(dep);
    }
    return text;
  };
  return with_dependencies(root);
}

std::string offered_qos_profiles_yaml(const QosProfile& qos) {
  // The policies as rmw's enum values (rmw/types.h: history keep_last 1; reliability reliable 1,
  // best_effort 2; durability transient_local 1, volatile 2; liveliness automatic 1), the form
  // rosbag2 wrote up to its bag version 8 and reads from a file that names no version — an MCAP
  // file without rosbag2's own metadata record, as this one — while its version-9 names
  // ("reliable") would fail there. The durations cotrack leaves unset are infinite, which rmw
  // reports as RMW_DURATION_INFINITE = {9223372036 s, 854775807 ns}.
  const int reliability = qos.reliability == QosProfile::Reliability::reliable ? 1 : 2;
  const int durability = qos.durability == QosProfile::Durability::transient_local ? 1 : 2;
  constexpr const char* infinite = "\n    sec: 9223372036\n    nsec: 854775807";
  return fmt::format(
      "- history: 1\n"
      "  depth: {}\n"
      "  reliability: {}\n"
      "  durability: {}\n"
      "  deadline:{}\n"
      "  lifespan:{}\n"
      "  liveliness: 1\n"
      "  liveliness_lease_duration:{}\n"
      "  avoid_ros_namespace_conventions: false",
      qos.depth, reliability, durability, infinite, infinite, infinite);
}

std::string ros_topic_of(const std::string& dds_topic) {
  if (dds_topic.rfind("rt/", 0) == 0) return dds_topic.substr(2);
  return dds_topic.empty() || dds_topic.front() != '/' ? "/" + dds_topic : dds_topic;
}

std::string recording_library() { return "cotrack " + std::string(embedded::kCotrackVersion); }

Ros2McapWriter::Ros2McapWriter(std::filesystem::path file, bool chunked, std::string key)
    : mcap_(std::move(file), McapOptions{"ros2", recording_library(), chunked}, std::move(key)) {}

std::uint16_t Ros2McapWriter::add_topic(const std::string& dds_topic, const std::string& ros_type,
                                        const QosProfile& qos) {
  auto it = schema_of_type_.find(ros_type);
  if (it == schema_of_type_.end())
    it = schema_of_type_.emplace(ros_type, mcap_.add_schema(ros_type, "ros2msg", ros2msg_definition(ros_type))).first;
  return mcap_.add_channel(it->second, ros_topic_of(dds_topic), "cdr",
                           {{"offered_qos_profiles", offered_qos_profiles_yaml(qos)}});
}

void Ros2McapWriter::write(std::uint16_t channel, std::int64_t log_time_ns, std::int64_t publish_time_ns,
                           std::span<const std::uint8_t> serialized) {
  // MCAP's times are unsigned; nothing cotrack records is stamped before its epoch.
  mcap_.write(channel, static_cast<std::uint64_t>(std::max<std::int64_t>(log_time_ns, 0)),
              static_cast<std::uint64_t>(std::max<std::int64_t>(publish_time_ns, 0)), serialized);
}

}  // namespace cotrack::runtime
