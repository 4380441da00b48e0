#pragma once
// The scenario's ROS 2 bindings, `runtime.ros` and `robots[k].ros` (docs/scenario-format.md),
// read into plain data (sim/scenario.hpp's RosBindingSpec): each value checked for its own
// syntax here — a name ROS 2 accepts, a known source or type — and the key's location kept for
// what only the resolution of the whole fleet can find (runtime/ros_bindings.hpp). Internal to
// src/io (scenario_sections.cpp calls it).

#include <yaml-cpp/yaml.h>

#include <string>

#include "cotrack/sim/scenario.hpp"
#include "yaml_reader.hpp"

namespace cotrack::io_internal {

/// `runtime.ros` (node: its value; absent or null: nothing set).
RosFleetSpec read_ros_fleet(const Reader& r, const YAML::Node& node);
/// `robots[k].ros` (key: "robots[k].ros").
RosBindingSpec read_ros_robot(const Reader& r, const YAML::Node& node, const std::string& key);

}  // namespace cotrack::io_internal
