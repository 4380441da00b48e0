#pragma once
// cotrack's processes as ROS 2 nodes in ROS 2's graph: what `ros2 node list` and
// `ros2 topic info -v` read.
//
// ROS 2 learns which nodes a DDS participant hosts, and which node owns which reader and
// writer, from the topic ros_discovery_info (no rt/ prefix), on which every participant
// publishes one rmw_dds_common/msg/ParticipantEntitiesInfo: its own GID and, per node, the
// node's namespace and name and the GIDs of its readers and writers. Reliable,
// transient-local, keep-last 1, and published again whenever the participant's endpoints
// change (rmw_dds_common's GraphCache and context). Without it ROS 2 still exchanges data
// but lists no node and names every endpoint's node _CREATED_BY_BARE_DDS_APP_.
//
// A GID is the entity's 16-byte DDS GUID (12-byte prefix, 4-byte entity id, as on the wire:
// what rmw_cyclonedds copies from dds_get_guid), zero-padded to the distro's Gid size:
// 16 bytes in Jazzy (rmw_dds_common 3.x, Gid.msg `char[16] data`), 24 in Humble (1.6.x,
// `char[24] data`). The two are different layouts under one DDS type name, so a participant
// speaks one of them (Participant::ros_distro, `--ros-distro`).
//
// cotrack's nodes: per hosted controller `/<namespace>/cotrack_node` (the namespace from
// TopicNames::ros_namespace); one `/cotrack_plant` per plant process, `/cotrack_leader`,
// `/cotrack_launch`. The discovery writer itself belongs to no node, as in rmw.

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "cotrack/runtime/dds.hpp"
#include "cotrack/runtime/wire.hpp"

namespace cotrack::runtime {

/// "jazzy" | "humble" → the distro; InputError naming `source` otherwise.
RosDistro parse_ros_distro(std::string_view text, const char* source = "--ros-distro");
const char* ros_distro_name(RosDistro d) noexcept;
/// rmw_dds_common's Gid size in bytes: 16 (Jazzy), 24 (Humble).
std::size_t gid_size(RosDistro d) noexcept;

/// The DDS GUID of an entity (participant, reader or writer), 16 bytes in wire order.
/// DdsError if `entity` is not one.
std::array<std::uint8_t, 16> guid_of(dds_entity_t entity);
/// The GUID as the distro's Gid: its 16 bytes, then zeros up to gid_size(d).
wire::Gid gid_of(const std::array<std::uint8_t, 16>& guid, RosDistro d);
/// ros_discovery_info's DDS type in the distro's layout (for a reader of it: foreign_writers.hpp).
const dds_topic_descriptor_t* discovery_descriptor(RosDistro d);

/// The names cotrack's nodes have in the graph (namespace "/" for those not per robot).
inline constexpr const char* kNodeName = "cotrack_node";
inline constexpr const char* kLeaderNodeName = "cotrack_leader";
inline constexpr const char* kPlantNodeName = "cotrack_plant";
inline constexpr const char* kLaunchNodeName = "cotrack_launch";

/// One participant's nodes and their endpoints, published on ros_discovery_info.
class RosGraph {
 public:
  /// Creates the ros_discovery_info writer (Participant's distro decides the Gid size).
  explicit RosGraph(const Participant& participant);
  ~RosGraph();
  RosGraph(const RosGraph&) = delete;
  RosGraph& operator=(const RosGraph&) = delete;

  /// A node, returned as its index for add_reader / add_writer. Not published until publish().
  std::size_t add_node(std::string node_namespace, std::string node_name);
  /// The reader or writer `entity` (a DDS handle) belongs to node `node`.
  void add_reader(std::size_t node, dds_entity_t entity);
  void add_writer(std::size_t node, dds_entity_t entity);
  /// Publishes the current state when it changed since the last publish (a transient-local
  /// sample, depth 1: a late subscriber gets the newest). Call after each batch of changes.
  void publish();

  /// What publish() sends.
  const wire::ParticipantEntitiesInfo& info() const noexcept { return info_; }
  /// The discovery writer's DDS handle.
  dds_entity_t writer_handle() const noexcept { return writer_.get(); }

 private:
  RosDistro distro_;
  wire::ParticipantEntitiesInfo info_;
  bool changed_ = true;
  Entity topic_;
  Entity writer_;
};

}  // namespace cotrack::runtime
