#pragma once
// ROS 2's grammar of names, as rcl checks them (rcl/validate_topic_name.c, rmw's
// validate_namespace): what a scenario's `ros` bindings and a node's `--ros-args -r` remappings
// may say. A name is tokens separated by '/'; a token is letters, digits and single
// underscores and does not start with a digit. A topic may be relative ("cmd_vel",
// "diff_drive_controller/cmd_vel"), absolute ("/vrpn_mocap/robot1/pose") or private ("~/x");
// it never ends with '/' and has no empty token. A namespace is absolute or relative, without
// '~'. A TF frame id is any text without spaces that does not start with '/' (tf2 refuses a
// leading slash).

#include <string>
#include <string_view>

namespace cotrack {

/// "" when `name` is a valid ROS 2 topic name, else why not (one phrase).
std::string ros_topic_problem(std::string_view name);
/// "" when `name` is a valid namespace ("tb3_0", "/fleet/tb3_0"; "/" alone is the root).
std::string ros_namespace_problem(std::string_view name);
/// "" when `name` is a valid TF frame id.
std::string tf_frame_problem(std::string_view name);

}  // namespace cotrack
