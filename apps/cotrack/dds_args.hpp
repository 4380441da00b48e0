#pragma once
// Options shared by the commands that join a DDS domain (plant, leader, and later node, launch).

#include <CLI/CLI.hpp>
#include <string>

namespace cotrack::cli {

struct DdsArgs {
  std::string domain;               ///< --domain (empty: ROS_DOMAIN_ID, else 0)
  std::string robot_prefix = "robot";
  std::string ros_distro = "jazzy";  ///< --ros-distro (parsed by runtime::parse_ros_distro)
};

inline void add_dds_options(CLI::App* cmd, DdsArgs& a, bool with_prefix = true) {
  cmd->add_option("--domain", a.domain,
                  "DDS domain id 0..232 (default: the environment's ROS_DOMAIN_ID, else 0)")
      ->type_name("D");
  cmd->add_option("--ros-distro", a.ros_distro,
                  "ROS 2 distribution whose graph to join: jazzy or humble (default jazzy; only the size of "
                  "ros_discovery_info's GIDs differs: 16 or 24 bytes)")
      ->type_name("D");
  if (with_prefix)
    cmd->add_option("--robot-prefix", a.robot_prefix,
                    "Robot I is named <prefix>I: topics rt/<prefix>I/cmd_vel, rt/<prefix>I/odom "
                    "(default robot; e.g. tb3_)")
        ->type_name("NAME");
}

inline constexpr const char* kDdsFooter =
    "DDS: Eclipse Cyclone DDS with ROS 2's wire format (topics rt/…, types pkg::msg::dds_::Name_),\n"
    "so ROS 2 nodes on the same domain see every message. Its configuration comes from\n"
    "CYCLONEDDS_URI; to stay on this machine use the loopback file shipped with cotrack:\n"
    "  export CYCLONEDDS_URI=file://$PWD/config/cyclonedds-loopback.xml\n"
    "See docs/runtime.md. SIGINT/SIGTERM (Ctrl-C) stop the process cleanly.\n"
    "Exit status: 0 ok or stopped, 1 internal error or no clock, 2 bad input or DDS cannot start.";

}  // namespace cotrack::cli
