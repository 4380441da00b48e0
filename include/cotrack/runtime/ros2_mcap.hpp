#pragma once
// MCAP's ros2 profile (mcap.dev/spec/registry, "ROS2"), as rosbag2's MCAP storage writes it and
// Foxglove, Lichtblick and `ros2 bag` read it: over io/mcap_writer.hpp, the ROS 2 side of a
// recording of cotrack's topics.
//
// - Header: profile `ros2`, library "cotrack <version>".
// - Schema: name the ROS type (`nav_msgs/msg/Odometry`), encoding `ros2msg`, data the type's
//   .msg definition followed by those of the types it uses, each once, depth first in name
//   order, each after a line of 80 '=' and a line `MSG: pkg/Type` — the text rosbag2 stores
//   (ros2msg_definition). cotrack's own types are msg/*.msg as they are in the repository;
//   ROS 2's standard types are given by their fields (the layouts of idl/, the defaults of
//   ROS 2's geometry_msgs/Quaternion), without ROS 2's comments.
// - Channel: topic the ROS name (`/robot1/odom`, the DDS topic without `rt`), message encoding
//   `cdr`, metadata `offered_qos_profiles`: a YAML list of the publisher's QoS in rosbag2's
//   format (policies as rmw's numbers, which rosbag2 reads from a file without its metadata
//   record; durations as sec/nsec, infinite as rmw reports it; offered_qos_profiles_yaml).
// - Message: the serialized sample as it goes over DDS, its 4-byte encapsulation header
//   (CDR little-endian `00 01`) included, as rosbag2 stores it.

#include <cstdint>
#include <filesystem>
#include <map>
#include <span>
#include <string>
#include <vector>

#include "cotrack/io/mcap_writer.hpp"
#include "cotrack/runtime/cdr.hpp"
#include "cotrack/runtime/dds.hpp"
#include "cotrack/runtime/wire.hpp"

namespace cotrack::runtime {

/// The ROS 2 name of a wire type, e.g. "nav_msgs/msg/Odometry".
template <class M>
const char* ros_type_name() noexcept;

/// The ros2msg schema of a ROS type ("nav_msgs/msg/Odometry"); std::invalid_argument for a
/// type cotrack does not send.
std::string ros2msg_definition(const std::string& ros_type);

/// The `offered_qos_profiles` metadata of a channel whose one publisher offers `qos`.
std::string offered_qos_profiles_yaml(const QosProfile& qos);

/// "rt/robot1/odom" → "/robot1/odom" (ROS 2's mapping of topic names onto DDS, reversed);
/// a name without the `rt/` prefix is returned with a leading '/'.
std::string ros_topic_of(const std::string& dds_topic);

/// The library string of cotrack's recordings ("cotrack 0.1.0").
std::string recording_library();

/// An MCAP file of ROS 2 topics: one channel per topic, one schema per type.
class Ros2McapWriter {
 public:
  /// `key`: the option that named the file, for error messages (e.g. "--mcap").
  explicit Ros2McapWriter(std::filesystem::path file, bool chunked = true, std::string key = "--mcap");

  /// The channel of a DDS topic (e.g. "rt/robot1/odom") of ROS type `ros_type` whose
  /// publisher offers `qos`; its schema is added the first time the type is.
  std::uint16_t add_topic(const std::string& dds_topic, const std::string& ros_type, const QosProfile& qos);
  template <class M>
  std::uint16_t add_topic(const std::string& dds_topic, const QosProfile& qos) {
    return add_topic(dds_topic, ros_type_name<M>(), qos);
  }

  /// A serialized sample (encapsulation header included) on `channel`.
  void write(std::uint16_t channel, std::int64_t log_time_ns, std::int64_t publish_time_ns,
             std::span<const std::uint8_t> serialized);
  /// m encoded as Cyclone's writer sends it (wire::encode, CDR little-endian).
  template <class M>
  void write_message(std::uint16_t channel, std::int64_t log_time_ns, std::int64_t publish_time_ns, const M& m) {
    const std::vector<std::uint8_t> bytes = wire::encode(m);
    write(channel, log_time_ns, publish_time_ns, bytes);
  }

  void close() { mcap_.close(); }
  std::uint64_t messages() const noexcept { return mcap_.messages(); }

 private:
  McapWriter mcap_;
  std::map<std::string, std::uint16_t> schema_of_type_;
};

}  // namespace cotrack::runtime
