// The schema of the scenario format (scenario_schema.hpp): every key as a dotted pattern,
// "[]" standing for any list index, in the order docs/scenario-format.md lists them.

#include "scenario_schema.hpp"

#include <algorithm>

#include "cotrack/io/scenario_file.hpp"
#include "message_text.hpp"

namespace cotrack {
namespace io_internal {
namespace {

const std::vector<std::string> kSchema = {
    "name",
    "leader", "leader.pose", "leader.pose[]", "leader.v", "leader.omega",
    "robots", "robots[]", "robots[].id", "robots[].pose", "robots[].pose[]",
    "robots[].offset", "robots[].offset[]",
    "robots[].drive", "robots[].drive.wheel_radius", "robots[].drive.axle_length",
    "robots[].drive.max_wheel_speed", "robots[].drive.saturation",
    "robots[].ros", "robots[].ros.namespace", "robots[].ros.cmd_vel", "robots[].ros.cmd_vel.topic",
    "robots[].ros.cmd_vel.type", "robots[].ros.pose", "robots[].ros.pose.source", "robots[].ros.pose.topic",
    "robots[].ros.pose.frame", "robots[].ros.base_frame", "robots[].ros.odom_origin", "robots[].ros.odom_origin[]",
    "graph", "graph.edges", "graph.edges[]", "graph.edges[][]",
    "graph.schedule", "graph.schedule.modes", "graph.schedule.modes[]",
    "graph.schedule.modes[].from", "graph.schedule.modes[].edges",
    "graph.schedule.modes[].edges[]", "graph.schedule.modes[].edges[][]",
    "graph.schedule.repeat", "graph.schedule.link_failures",
    "graph.schedule.link_failures.mean_up", "graph.schedule.link_failures.mean_down",
    "controller", "controller.law", "controller.kv", "controller.komega", "controller.period",
    "controller.kx", "controller.ky", "controller.ktheta",
    "controller.trigger", "controller.trigger.rule", "controller.trigger.c0", "controller.trigger.c1",
    "controller.trigger.alpha", "controller.trigger.predictor",
    "simulation", "simulation.t_final", "simulation.output_period", "simulation.tolerances",
    "simulation.tolerances.abs", "simulation.tolerances.rel", "simulation.divergence_bound",
    "analysis", "analysis.pe_window", "analysis.threshold", "analysis.threshold.relative",
    "seed",
    "network", "network.delay", "network.delay.uniform", "network.delay.uniform[]",
    "network.loss", "network.loss.gilbert_elliott", "network.loss.gilbert_elliott.p_gb",
    "network.loss.gilbert_elliott.p_bg", "network.loss.gilbert_elliott.loss_good",
    "network.loss.gilbert_elliott.loss_bad", "network.compensation",
    "sensing", "sensing.noise", "sensing.noise.x", "sensing.noise.y", "sensing.noise.theta",
    "clocks", "clocks.phase", "clocks.phase.uniform", "clocks.phase.uniform[]",
    "clocks.drift_ppm", "clocks.drift_ppm.uniform", "clocks.drift_ppm.uniform[]", "clocks.jitter",
    "clocks.robots", "clocks.robots[]", "clocks.robots[].id", "clocks.robots[].phase",
    "clocks.robots[].drift_ppm", "clocks.robots[].jitter",
    "runtime", "runtime.gather", "runtime.stale_after", "runtime.odom_timeout", "runtime.initial_branch",
    "runtime.accept_foreign", "runtime.ros", "runtime.ros.distro", "runtime.ros.cmd_vel", "runtime.ros.cmd_vel.topic", "runtime.ros.cmd_vel.type",
    "runtime.ros.pose", "runtime.ros.pose.source", "runtime.ros.pose.topic", "runtime.ros.pose.frame",
    "runtime.ros.base_frame",
    "drive", "drive.wheel_radius", "drive.axle_length", "drive.max_wheel_speed", "drive.saturation",
    "safety", "safety.radius",
    "arena", "arena.x", "arena.x[]", "arena.y", "arena.y[]",
};

}  // namespace

std::string pattern_of(const std::string& key) {
  std::string out;
  bool in_index = false;
  for (char c : key) {
    if (c == '[') in_index = true, out += '[';
    else if (c == ']') in_index = false, out += ']';
    else if (!in_index) out += c;
  }
  return out;
}

bool in_schema(const std::string& pattern) {
  return std::find(kSchema.begin(), kSchema.end(), pattern) != kSchema.end();
}

std::vector<std::string> children_of(const std::string& pattern) {
  const std::string prefix = pattern.empty() ? "" : pattern + ".";
  std::vector<std::string> names;
  for (const std::string& key : kSchema) {
    if (key.size() <= prefix.size() || key.compare(0, prefix.size(), prefix) != 0) continue;
    const std::string rest = key.substr(prefix.size());
    if (rest.find_first_of(".[") == std::string::npos) names.push_back(rest);
  }
  return names;
}

namespace {

/// "robots[].offset" → "robots[k].offset".
std::string shown_pattern(const std::string& key) {
  std::string out;
  for (std::size_t i = 0; i < key.size(); ++i) {
    if (key.compare(i, 2, "[]") == 0) out += "[k]", ++i;
    else out += key[i];
  }
  return out;
}

/// The last name of a schema key ("controller.period" → "period"); "" for a list position.
std::string last_name(const std::string& key) {
  if (!key.empty() && key.back() == ']') return "";
  const std::size_t dot = key.rfind('.');
  return dot == std::string::npos ? key : key.substr(dot + 1);
}

std::string parent_of(const std::string& key) {
  const std::size_t dot = key.rfind('.');
  return dot == std::string::npos ? "" : key.substr(0, dot);
}

std::string did_you_mean(const std::vector<std::string>& keys) {
  std::string out = " (did you mean ";
  for (std::size_t i = 0; i < keys.size(); ++i)
    out += (i == 0 ? "" : i + 1 == keys.size() ? " or " : ", ") + shown_pattern(keys[i]);
  return out + "?)";
}

std::vector<std::string> keys_named(const std::string& name, const std::string& pattern) {
  std::vector<std::string> out;
  for (const std::string& key : kSchema)
    if (last_name(key) == name && parent_of(key) != pattern && out.size() < 3) out.push_back(key);
  return out;
}

}  // namespace

std::string elsewhere_hint(const std::string& name, const std::string& pattern) {
  if (name.empty() || name.size() > 64) return "";
  if (const std::vector<std::string> keys = keys_named(name, pattern); !keys.empty()) return did_you_mean(keys);
  // A typo of a key elsewhere: one edit only, and not a key inside this map's own subtree
  // (there a near name is more often another word: graph.nodes is not graph.schedule.modes).
  if (name.size() < 4) return "";
  const std::string inside = pattern.empty() ? std::string("\x01") : pattern + ".";
  std::vector<std::string> keys;
  for (const std::string& key : kSchema) {
    const std::string n = last_name(key);
    if (n.empty() || key.rfind(inside, 0) == 0 || edit_distance(name, n) != 1) continue;
    if (keys.size() < 3) keys.push_back(key);
  }
  return keys.empty() ? "" : did_you_mean(keys);
}

std::string unknown_key_hint(const std::string& name, const std::string& pattern,
                             const std::vector<std::string>& names) {
  std::string same_level = suggestion(name, names);
  if (same_level.empty() && name.size() >= 3)  // a key of this map that the name begins: drift → drift_ppm
    for (const std::string& n : names)
      if (n.size() > name.size() && n.compare(0, name.size(), name) == 0) {
        same_level = " (did you mean '" + n + "'?)";
        break;
      }
  return same_level.empty() ? elsewhere_hint(name, pattern) : same_level;
}

}  // namespace io_internal

const std::vector<std::string>& scenario_schema_keys() { return io_internal::kSchema; }

}  // namespace cotrack
