#pragma once
// cmd_vel in either of ROS 2's two shapes: geometry_msgs/Twist (Humble-style bases) or
// geometry_msgs/TwistStamped (Jazzy's TurtleBot3, Nav2, diff_drive_controller), chosen by
// `--cmd-vel twist|twist-stamped`. A unicycle uses linear.x = v and angular.z = ω; the other
// components are written 0 and ignored on reading (but must be finite, or the message is
// dropped and counted).

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "cotrack/model/pose.hpp"
#include "cotrack/runtime/dds.hpp"
#include "cotrack/runtime/wire.hpp"

namespace cotrack::runtime {

enum class CmdVelType { twist, twist_stamped };
/// "twist" | "twist-stamped"; InputError ("--cmd-vel") otherwise.
CmdVelType parse_cmd_vel_type(std::string_view text);
const char* cmd_vel_type_name(CmdVelType t) noexcept;

/// Publishes velocity commands (QoS: reliable, volatile, depth 10, as ROS 2's default).
class CmdVelWriter {
 public:
  /// `frame_id`: the TwistStamped header's frame (e.g. "robot1/base_link"); unused for Twist.
  CmdVelWriter(const Participant& participant, const std::string& topic, CmdVelType type, std::string frame_id = "");
  /// `stamp` goes into a TwistStamped's header (the time of the command on the fleet's clock).
  void write(const Velocity& u, const wire::Time& stamp);
  std::uint32_t matched_readers() const;
  CmdVelType type() const noexcept { return type_; }
  /// The DDS writer's handle (for runtime/ros_graph.hpp).
  dds_entity_t handle() const noexcept { return twist_ ? twist_->handle() : stamped_->handle(); }

 private:
  CmdVelType type_;
  std::string frame_id_;
  std::unique_ptr<Writer<wire::Twist>> twist_;
  std::unique_ptr<Writer<wire::TwistStamped>> stamped_;
};

/// Receives velocity commands (QoS: best effort, depth 10: matches any publisher).
class CmdVelReader {
 public:
  CmdVelReader(const Participant& participant, const std::string& topic, CmdVelType type);

  struct Command {
    Velocity u;
    std::optional<std::int64_t> stamp_ns;  ///< TwistStamped only: its header stamp
    std::int64_t taken_at_ns = 0;          ///< system clock when taken
    std::uint64_t publication_handle = 0;  ///< its writer's (DDS sample info)
  };
  /// Every command waiting, oldest first (invalid ones dropped and counted).
  std::vector<Command> take();
  void attach_to(WaitSet& waitset) const;
  std::uint64_t accepted() const noexcept;
  std::uint64_t rejected() const noexcept;
  /// The DDS reader's handle (for runtime/ros_graph.hpp).
  dds_entity_t handle() const noexcept { return twist_ ? twist_->handle() : stamped_->handle(); }

 private:
  std::unique_ptr<Reader<wire::Twist>> twist_;
  std::unique_ptr<Reader<wire::TwistStamped>> stamped_;
};

}  // namespace cotrack::runtime
