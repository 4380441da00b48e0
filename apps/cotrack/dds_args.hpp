#pragma once
// Options shared by the commands that join a DDS domain (plant, leader, and later node, launch).

#include <CLI/CLI.hpp>
#include <cstdio>
#include <string>

#include "cotrack/runtime/dds.hpp"
#include "cotrack/runtime/security/environment.hpp"

namespace cotrack::cli {

struct DdsArgs {
  std::string domain;               ///< --domain (empty: ROS_DOMAIN_ID, else 0)
  std::string robot_prefix = "robot";
  std::string ros_distro = "jazzy";  ///< --ros-distro (parsed by runtime::parse_ros_distro)
  std::string enclave;               ///< --enclave (empty: the process's default when secured)
  bool ros_args = false;             ///< --ros-args: accepted, as ROS 2 spells `--ros-args --enclave E`
};

inline void add_dds_options(CLI::App* cmd, DdsArgs& a, bool with_prefix = true) {
  cmd->add_option("--domain", a.domain,
                  "DDS domain id 0..232 (default: the environment's ROS_DOMAIN_ID, else 0)")
      ->type_name("D");
  cmd->add_option("--ros-distro", a.ros_distro,
                  "ROS 2 distribution whose graph to join: jazzy or humble (default jazzy; only the size of "
                  "ros_discovery_info's GIDs differs: 16 or 24 bytes)")
      ->type_name("D");
  cmd->add_option("--enclave", a.enclave,
                  "DDS Security enclave of this process, e.g. /cotrack/robot1, when ROS_SECURITY_ENABLE=true\n"
                  "(files in $ROS_SECURITY_KEYSTORE/enclaves/E; ROS_SECURITY_ENCLAVE_OVERRIDE wins; docs/security.md)")
      ->type_name("E");
  cmd->add_flag("--ros-args", a.ros_args,
                "Where ROS 2's arguments begin: accepted, so that `--ros-args --enclave E` (and, for node,\n"
                "`--ros-args -r FROM:=TO`) work as in ROS 2");
  if (with_prefix)
    cmd->add_option("--robot-prefix", a.robot_prefix,
                    "Robot I is named <prefix>I: topics rt/<prefix>I/cmd_vel, rt/<prefix>I/odom "
                    "(default robot; e.g. tb3_),\nunless the scenario's robots[k].ros.namespace names it")
        ->type_name("NAME");
}

/// The participant security of a command's process (runtime/security/environment.hpp): a
/// Permissive process that runs unsecured says why on stderr, prefixed by `who`.
inline runtime::ParticipantSecurity participant_security(const DdsArgs& a, const std::string& default_enclave,
                                                         const std::string& who) {
  return runtime::security::resolve_security(a.enclave, default_enclave, [&](const std::string& line) {
    std::fprintf(stderr, "%s: %s\n", who.c_str(), line.c_str());
  });
}

inline constexpr const char* kDdsFooter =
    "DDS: Eclipse Cyclone DDS with ROS 2's wire format (topics rt/…, types pkg::msg::dds_::Name_),\n"
    "so ROS 2 nodes on the same domain see every message. Its configuration comes from\n"
    "CYCLONEDDS_URI; to stay on this machine use the loopback file shipped with cotrack:\n"
    "  export CYCLONEDDS_URI=file://$PWD/config/cyclonedds-loopback.xml\n"
    "Secured as ROS 2 nodes are: ROS_SECURITY_ENABLE=true, ROS_SECURITY_KEYSTORE, ROS_SECURITY_STRATEGY,\n"
    "--enclave (docs/security.md; keystores from `cotrack security init`).\n"
    "See docs/runtime.md. SIGINT/SIGTERM (Ctrl-C) stop the process cleanly.\n"
    "Exit status: 0 ok or stopped, 1 internal error or no clock, 2 bad input or DDS cannot start.";

}  // namespace cotrack::cli
