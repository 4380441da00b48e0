// The schema of the scenario format (scenario_schema.hpp): every key as a dotted pattern,
// "[]" standing for any list index, in the order docs/scenario-format.md lists them.

#include "scenario_schema.hpp"

#include <algorithm>

#include "cotrack/io/scenario_file.hpp"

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

}  // namespace io_internal

const std::vector<std::string>& scenario_schema_keys() { return io_internal::kSchema; }

}  // namespace cotrack
