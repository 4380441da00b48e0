// The scenario's sections, read from its YAML tree into a Scenario (scenario_sections.hpp):
// one reader per section of docs/scenario-format.md (leader, robots, graph, controller,
// simulation, analysis, the imperfections, runtime, drive, safety and arena), each checking
// its keys and values with the typed reader (yaml_reader.hpp) and the rules between them
// (a trigger needs a law that broadcasts at samples, clocks need a sampled law, …).

#include "scenario_sections.hpp"

#include <cmath>
#include <cstdint>
#include <exception>
#include <functional>
#include <map>
#include <optional>
#include <utility>

#include "cotrack/graph/digraph.hpp"
#include "cotrack/sim/clock_draws.hpp"
#include "message_text.hpp"
#include "scenario_ros.hpp"

namespace cotrack::io_internal {
namespace {

Saturation read_saturation(const Reader& r, const YAML::Node& node, const std::string& key) {
  const std::vector<std::string> names = {"clip", "keep-curvature"};
  const std::string name = r.text(node, key);
  if (name == "clip") return Saturation::clip;
  if (name == "keep-curvature") return Saturation::keep_curvature;
  r.fail(key, node,
         "unknown saturation " + in_quotes(name) + suggestion(name, names) + "; expected one of " +
             join(names, ", "));
}

/// A differential-drive base (model/drive.hpp): a preset's name, or
/// {wheel_radius, axle_length, max_wheel_speed, saturation}.
DriveSpec read_drive(const Reader& r, const YAML::Node& node, const std::string& key) {
  const std::vector<std::string>& presets = drive_preset_names();
  const std::string shape = "a drive preset (" + join(presets, ", ") +
                            ") or a map {wheel_radius, axle_length, max_wheel_speed, saturation}";
  if (node.IsScalar() && !node.Scalar().empty()) {
    const std::string name = node.Scalar();
    if (auto preset = drive_preset(name)) return *preset;
    r.fail(key, node, "unknown drive preset " + in_quotes(name) + suggestion(name, presets) + "; expected " + shape);
  }
  if (!node.IsMap()) r.fail(key, node, "expected " + shape + ", got " + describe(node));
  r.expect_map(node, key);
  r.require(node, key, "wheel_radius", "the wheel radius r > 0 (m)");
  r.require(node, key, "axle_length", "the axle length L > 0 (m), between the wheels' contact points");
  r.require(node, key, "max_wheel_speed", "the wheel speed limit > 0 (rad/s)");
  DriveSpec d;
  d.wheel_radius_m = r.positive(node["wheel_radius"], key + ".wheel_radius", "a wheel radius (m)");
  d.axle_length_m = r.positive(node["axle_length"], key + ".axle_length", "an axle length (m)");
  d.max_wheel_speed_rad_s =
      r.positive(node["max_wheel_speed"], key + ".max_wheel_speed", "a wheel speed limit (rad/s)");
  if (node["saturation"].IsDefined()) d.saturation = read_saturation(r, node["saturation"], key + ".saturation");
  return d;
}

LeaderReference read_leader(const Reader& r, const YAML::Node& node) {
  const std::string key = "leader";
  r.expect_map(node, key);
  r.require(node, key, "pose", "the leader's initial pose [x, y, theta]");
  r.require(node, key, "v", "the leader's speed v0(t), an expression of t");
  r.require(node, key, "omega", "the leader's turn rate omega0(t), an expression of t");
  const Pose pose = r.pose(node["pose"], "leader.pose");
  Expression v = r.expression(node["v"], "leader.v");
  Expression omega = r.expression(node["omega"], "leader.omega");
  return LeaderReference(pose, std::move(v), std::move(omega));
}

/// Robots in id order. Ids must be 1..N, each once: with N entries it suffices that
/// each is in range and none repeats.
std::vector<RobotSpec> read_robots(const Reader& r, const YAML::Node& node) {
  if (!node.IsSequence())
    r.fail("robots", node,
           "expected a list of robots, each {id, pose, offset}, got " + describe(node));
  if (node.size() == 0) r.fail("robots", node, "expected at least one robot, got an empty list");
  const int n = static_cast<int>(node.size());
  std::vector<RobotSpec> robots(node.size());
  std::vector<std::string> id_seen_at(node.size());  // id-1 → "robots[k] (line L)"
  for (std::size_t k = 0; k < node.size(); ++k) {
    const YAML::Node robot = node[k];
    const std::string key = item_key("robots", k);
    r.expect_map(robot, key);
    r.require(robot, key, "id", "the robot's id, an integer 1.." + std::to_string(n));
    r.require(robot, key, "pose", "the robot's initial pose [x, y, theta]");
    const std::string id_key = key + ".id";
    const int id = r.integer(robot["id"], id_key, "a robot id");
    if (id < 1 || id > n)
      r.fail(id_key, robot["id"],
             "robot id " + std::to_string(id) + " is out of range: with " + std::to_string(n) +
                 (n == 1 ? " robot the id must be 1" : " robots the ids must be 1.." + std::to_string(n)) +
                 ", each once");
    std::string& seen = id_seen_at[static_cast<std::size_t>(id - 1)];
    if (!seen.empty())
      r.fail(id_key, robot["id"], "duplicate robot id " + std::to_string(id) + " (also " + seen + ")");
    seen = key + " (line " + std::to_string(r.at(id_key, robot["id"]).line) + ")";
    RobotSpec& spec = robots[static_cast<std::size_t>(id - 1)];
    spec.id = id;
    spec.initial_pose = r.pose(robot["pose"], key + ".pose");
    if (robot["offset"].IsDefined()) {
      const std::vector<double> p = r.numbers(robot["offset"], key + ".offset", {"px", "py"});
      spec.offset = {p[0], p[1]};
    }
    if (robot["drive"].IsDefined()) spec.drive = read_drive(r, robot["drive"], key + ".drive");
    spec.ros = read_ros_robot(r, robot["ros"], key + ".ros");
  }
  return robots;
}

/// One [from, to, weight?] entry, checked by graph/'s EdgeChecker (the duplicate named by
/// where the first copy is, among `edges_node`).
Edge read_edge(const Reader& r, const YAML::Node& node, const std::string& key, int n,
               EdgeChecker& checker, const YAML::Node& edges_node) {
  if (!node.IsSequence() || node.size() < 2 || node.size() > 3)
    r.fail(key, node, "expected an edge [from, to] or [from, to, weight], got " + describe(node));
  const std::string nodes = "(nodes are 0 = leader, 1.." + std::to_string(n) + " = robots)";
  Edge edge;
  edge.from = r.integer(node[0], key, "the edge's 'from' node");
  edge.to = r.integer(node[1], key, "the edge's 'to' node");
  const std::string arrow = std::to_string(edge.from) + " -> " + std::to_string(edge.to);
  // The edge is checked with its default weight 1 before the weight is read, so a bad node is
  // named first; the weight is then read by positive(), which admits only finite numbers > 0.
  switch (checker.check(edge)) {
    case EdgeFault::none: break;
    case EdgeFault::unknown_source:
      r.fail(key, node[0], "edge " + arrow + " starts at unknown node " + std::to_string(edge.from) +
                               " " + nodes);
    case EdgeFault::into_leader:
      r.fail(key, node[1], "edge " + arrow + " ends at the leader (node 0), which listens to no "
                           "one; 'to' must be a robot 1.." + std::to_string(n));
    case EdgeFault::unknown_target:
      r.fail(key, node[1], "edge " + arrow + " ends at unknown node " + std::to_string(edge.to) +
                               " " + nodes);
    case EdgeFault::self_loop:
      r.fail(key, node, "self-loop " + arrow + "; an edge must join two different nodes");
    case EdgeFault::bad_weight:
      r.fail(key, node, "the edge weight a_ij must be positive and finite");
    case EdgeFault::duplicate: {
      const std::size_t k = checker.first_index(edge);
      const std::string first = item_key(key.substr(0, key.rfind('[')), k);  // the same list
      r.fail(key, node, "duplicate edge " + arrow + " (also " + first + " (line " +
                            std::to_string(r.at(first, edges_node[k]).line) + "))");
    }
  }
  if (node.size() == 3) edge.weight = r.positive(node[2], key, "the edge weight a_ij");
  return edge;
}

/// A list of edges (graph.edges, or one mode's edges): each checked by read_edge, none twice.
std::vector<Edge> read_edge_list(const Reader& r, const YAML::Node& node, const std::string& key,
                                 int n) {
  if (!node.IsSequence())
    r.fail(key, node, "expected a list of edges [from, to, weight], got " + describe(node));
  std::vector<Edge> edges;
  EdgeChecker checker(n, node.size());
  for (std::size_t k = 0; k < node.size(); ++k)
    edges.push_back(read_edge(r, node[k], item_key(key, k), n, checker, node));
  return edges;
}

/// The graph of `edges`; unless the options say otherwise, every robot must be reachable
/// from the leader (reported at `key`, `what` naming the edges, e.g. "the union of ...").
Digraph checked_digraph(const Reader& r, int n, std::vector<Edge> edges, const std::string& key,
                        const YAML::Node& node, const std::string& what) {
  Digraph graph;
  try {
    graph = Digraph(n, std::move(edges));
  } catch (const std::exception& e) {  // unreachable after the checks of read_edge_list; kept as a net
    r.fail(key, node, one_line(e.what()));
  }
  const std::vector<int> unreachable = graph.unreachable_from_leader();
  if (!unreachable.empty() && r.options().require_spanning_tree) {
    std::vector<std::string> ids;
    for (int i : unreachable) ids.push_back(std::to_string(i));
    const bool one = ids.size() == 1;
    r.fail(key, node,
           what + std::string(one ? "robot " : "robots ") + join(ids, ", ") +
               " cannot be reached from the leader (node 0); "
               "Assumption 3 needs a directed spanning tree rooted at the leader: add edges so "
               "that a path leads from node 0 to every robot");
  }
  return graph;
}

struct GraphSection {
  Digraph graph;           // graph.edges, or the union of the modes' edges
  GraphSchedule schedule;
};

/// graph.schedule.modes: each {from, edges}, the first from 0, strictly in time order.
std::vector<GraphMode> read_modes(const Reader& r, const YAML::Node& node, int n) {
  const std::string key = "graph.schedule.modes";
  if (!node.IsSequence())
    r.fail(key, node, "expected a list of modes, each {from: t, edges: [...]}, got " + describe(node));
  if (node.size() == 0)
    r.fail(key, node, "expected at least one mode {from: 0, edges: [...]}, got an empty list");
  std::vector<GraphMode> modes;
  for (std::size_t k = 0; k < node.size(); ++k) {
    const YAML::Node mode = node[k];
    const std::string mode_key = item_key(key, k);
    r.expect_map(mode, mode_key);
    r.require(mode, mode_key, "from", "the time (seconds) from which this mode holds");
    r.require(mode, mode_key, "edges", "the mode's list of edges [from, to, weight]");
    GraphMode m;
    const std::string from_key = mode_key + ".from";
    m.from_s = r.non_negative(mode["from"], from_key, "a start time (seconds)");
    if (k == 0 && m.from_s != 0.0)
      r.fail(from_key, mode["from"],
             "the first mode must start at 0 (it is the graph from the start), got " +
                 Reader::shown(mode["from"], m.from_s));
    if (k > 0 && !(m.from_s > modes.back().from_s))
      r.fail(from_key, mode["from"],
             "modes must be in time order: from " + Reader::shown(mode["from"], m.from_s) +
                 " is not after " + item_key(key, k - 1) + ".from = " +
                 format_number(modes.back().from_s));
    m.edges = read_edge_list(r, mode["edges"], mode_key + ".edges", n);
    modes.push_back(std::move(m));
  }
  return modes;
}

/// graph: either static edges (optionally failing at random: schedule.link_failures), or
/// a schedule of modes whose union is the scenario's graph (graph.edges then absent).
GraphSection read_graph(const Reader& r, const YAML::Node& node, int n) {
  r.expect_map(node, "graph");
  const YAML::Node sched = node["schedule"];
  const bool has_schedule = r.optional_map(sched, "graph.schedule");
  const bool has_modes = has_schedule && sched["modes"].IsDefined();
  const bool has_failures = has_schedule && sched["link_failures"].IsDefined();
  if (has_modes && has_failures)
    r.fail("graph.schedule.link_failures", sched["link_failures"],
           "modes and link_failures exclude each other: a schedule is either a list of modes or "
           "random failures of the edges of graph.edges");
  if (has_modes && node["edges"].IsDefined())
    r.fail("graph.schedule.modes", sched["modes"],
           "graph.edges and graph.schedule.modes exclude each other: with modes, the graph is the "
           "union of the modes' edges; remove graph.edges");
  if (!has_modes)
    r.require(node, "graph", "edges",
              "a list of edges [from, to, weight] (or graph.schedule.modes)");
  if (has_failures) {
    r.expect_map(sched["link_failures"], "graph.schedule.link_failures");
    r.require(sched["link_failures"], "graph.schedule.link_failures", "mean_up",
              "the mean time (seconds) an edge stays up");
    r.require(sched["link_failures"], "graph.schedule.link_failures", "mean_down",
              "the mean time (seconds) an edge stays down");
  }

  GraphSection out;
  if (!has_modes) {
    const YAML::Node edges = node["edges"];
    out.graph = checked_digraph(r, n, read_edge_list(r, edges, "graph.edges", n), "graph.edges",
                                edges, "");
  }
  if (!has_schedule) return out;
  GraphSchedule& schedule = out.schedule;
  if (has_modes) {
    schedule.modes = read_modes(r, sched["modes"], n);
    // The union, first weight seen, so the analysis keeps one Digraph.
    std::vector<Edge> all;
    std::map<std::pair<int, int>, bool> seen;
    for (const GraphMode& m : schedule.modes)
      for (const Edge& e : m.edges)
        if (seen.emplace(std::pair{e.from, e.to}, true).second) all.push_back(e);
    out.graph = checked_digraph(r, n, std::move(all), "graph.schedule.modes", sched["modes"],
                                "in the union of the modes' edges, ");
  }
  const YAML::Node repeat = sched["repeat"];
  if (repeat.IsDefined()) {
    if (!has_modes)
      r.fail("graph.schedule.repeat", repeat,
             "repeat is the period of a list of modes; expected graph.schedule.modes with it");
    const double period = r.positive(repeat, "graph.schedule.repeat", "a repeat period (seconds)");
    const double last = schedule.modes.back().from_s;
    if (!(period > last))
      r.fail("graph.schedule.repeat", repeat,
             "expected a repeat period longer than the last mode's start (" +
                 item_key("graph.schedule.modes", schedule.modes.size() - 1) + ".from = " +
                 format_number(last) + "), got " + Reader::shown(repeat, period));
    schedule.repeat_s = period;
  }
  if (has_failures) {
    const YAML::Node lf = sched["link_failures"];
    LinkFailures f;
    f.mean_up_s = r.positive(lf["mean_up"], "graph.schedule.link_failures.mean_up",
                             "a mean up time (seconds)");
    f.mean_down_s = r.positive(lf["mean_down"], "graph.schedule.link_failures.mean_down",
                               "a mean down time (seconds)");
    schedule.link_failures = f;
  }
  return out;
}

/// The law; `kanayama` is (K4) sampled at T0 when `sampled` (the file gives a period), else (K2).
Law read_law(const Reader& r, const YAML::Node& node, bool sampled) {
  const std::vector<std::string> names = {"continuous", "sampled", "naive-hold", "kanayama"};
  const std::string name = r.text(node, "controller.law");
  if (name == "continuous") return Law::continuous;
  if (name == "sampled") return Law::sampled;
  if (name == "naive-hold") return Law::naive_hold;
  if (name == "kanayama") return sampled ? Law::kanayama_sampled : Law::kanayama;
  r.fail("controller.law", node,
         "unknown law " + in_quotes(name) + suggestion(name, names) + "; expected one of " +
             join(names, ", "));
}

/// `controller.trigger` (control/trigger.hpp): rule periodic | threshold, c0, c1, alpha >= 0,
/// predictor hold | leader. Only the paper's sampled laws broadcast at samples.
TriggerSpec read_trigger(const Reader& r, const YAML::Node& node, Law law) {
  TriggerSpec spec;
  if (!r.optional_map(node, "controller.trigger")) return spec;
  r.require(node, "controller.trigger", "rule", "periodic or threshold");
  const std::vector<std::string> rules = {"periodic", "threshold"};
  const std::string rule = r.text(node["rule"], "controller.trigger.rule");
  if (rule == "periodic") spec.rule = TriggerRule::periodic;
  else if (rule == "threshold") spec.rule = TriggerRule::threshold;
  else
    r.fail("controller.trigger.rule", node["rule"],
           "unknown rule " + in_quotes(rule) + suggestion(rule, rules) + "; expected one of " + join(rules, ", "));
  if (node["c0"].IsDefined()) spec.c0 = r.non_negative(node["c0"], "controller.trigger.c0", "a threshold c0");
  if (node["c1"].IsDefined()) spec.c1 = r.non_negative(node["c1"], "controller.trigger.c1", "a threshold c1");
  if (node["alpha"].IsDefined())
    spec.alpha = r.non_negative(node["alpha"], "controller.trigger.alpha", "a decay rate alpha (1/s)");
  if (node["predictor"].IsDefined()) {
    const std::vector<std::string> names = {"hold", "leader"};
    const std::string p = r.text(node["predictor"], "controller.trigger.predictor");
    if (p == "hold") spec.predictor = TriggerPredictor::hold;
    else if (p == "leader") spec.predictor = TriggerPredictor::leader;
    else
      r.fail("controller.trigger.predictor", node["predictor"],
             "unknown predictor " + in_quotes(p) + suggestion(p, names) + "; expected one of " + join(names, ", "));
  }
  if (!spec.periodic() && law != Law::sampled && law != Law::naive_hold)
    r.fail("controller.trigger", node,
           std::string("event-triggered broadcasting needs a law whose robots broadcast at samples (sampled or "
                       "naive-hold), but controller.law is ") +
               law_name(law));
  return spec;
}

/// The controller, and its period if the file gives one (the default output period).
std::pair<ControllerSpec, std::optional<double>> read_controller(const Reader& r,
                                                                 const YAML::Node& node) {
  const std::string key = "controller";
  r.expect_map(node, key);
  r.require(node, key, "law", "continuous, sampled, naive-hold or kanayama");
  ControllerSpec spec;
  spec.law = read_law(r, node["law"], node["period"].IsDefined());
  // Kanayama's law (K2) has gains of its own; k_v, k_omega are the paper's laws' (read if given,
  // so that one file serves `cotrack compare` under every law).
  if (!is_kanayama(spec.law)) {
    r.require(node, key, "kv", "the speed gain k_v > 0");
    r.require(node, key, "komega", "the heading gain k_omega > 0");
  }
  if (spec.law != Law::continuous && !is_kanayama(spec.law))
    r.require(node, key, "period",
              std::string("the sampling period T0 > 0 in seconds (the ") + law_name(spec.law) +
                  " law samples)");
  if (node["kv"].IsDefined()) spec.gains.kv = r.positive(node["kv"], "controller.kv", "a gain k_v");
  if (node["komega"].IsDefined())
    spec.gains.komega = r.positive(node["komega"], "controller.komega", "a gain k_omega");
  if (node["kx"].IsDefined()) spec.kanayama.kx = r.positive(node["kx"], "controller.kx", "Kanayama's gain K_x (1/s)");
  if (node["ky"].IsDefined()) spec.kanayama.ky = r.positive(node["ky"], "controller.ky", "Kanayama's gain K_y (1/m^2)");
  if (node["ktheta"].IsDefined())
    spec.kanayama.ktheta = r.positive(node["ktheta"], "controller.ktheta", "Kanayama's gain K_theta (1/m)");
  spec.trigger = read_trigger(r, node["trigger"], spec.law);
  std::optional<double> period;
  if (node["period"].IsDefined()) {
    period = r.positive(node["period"], "controller.period", "a sampling period T0 (seconds)");
    spec.period_s = *period;
  }
  return {spec, period};
}

SimulationSpec read_simulation(const Reader& r, const YAML::Node& node,
                               std::optional<double> controller_period) {
  const std::string key = "simulation";
  r.expect_map(node, key);
  r.require(node, key, "t_final", "the simulated duration in seconds, > 0");
  SimulationSpec spec;
  spec.t_final_s = r.positive(node["t_final"], "simulation.t_final", "a duration t_final (seconds)");
  const YAML::Node out = node["output_period"];
  if (out.IsDefined()) {
    spec.output_period_s = r.positive(out, "simulation.output_period", "an output period (seconds)");
    if (spec.output_period_s > spec.t_final_s)
      r.fail("simulation.output_period", out,
             "output_period " + format_number(spec.output_period_s) + " is longer than t_final " +
                 format_number(spec.t_final_s) + "; expected 0 < output_period <= t_final");
  } else {
    spec.output_period_s = controller_period.value_or(0.04);
    if (spec.output_period_s > spec.t_final_s)
      r.fail("simulation.output_period", node,
             "the default output_period " + format_number(spec.output_period_s) + " (" +
                 (controller_period ? "the controller period" : "0.04 s") +
                 ") is longer than t_final " + format_number(spec.t_final_s) +
                 "; set simulation.output_period <= t_final");
  }
  const YAML::Node tol = node["tolerances"];
  if (r.optional_map(tol, "simulation.tolerances")) {
    if (tol["abs"].IsDefined())
      spec.abs_tolerance = r.positive(tol["abs"], "simulation.tolerances.abs", "a tolerance");
    if (tol["rel"].IsDefined())
      spec.rel_tolerance = r.positive(tol["rel"], "simulation.tolerances.rel", "a tolerance");
  }
  if (node["divergence_bound"].IsDefined())  // the one divergence rule's bound (sim/divergence.hpp)
    spec.divergence_bound = r.positive(node["divergence_bound"], "simulation.divergence_bound",
                                       "a bound on the max formation error E");
  return spec;
}

AnalysisSpec read_analysis(const Reader& r, const YAML::Node& node) {
  AnalysisSpec spec;
  if (!r.optional_map(node, "analysis")) return spec;
  if (node["pe_window"].IsDefined())
    spec.pe_window_s = r.positive(node["pe_window"], "analysis.pe_window", "a window T (seconds)");
  // analysis.threshold: E's units, or {relative: f} of the formation's size (analysis/convergence.hpp).
  if (const YAML::Node t = node["threshold"]; t.IsDefined()) {
    if (t.IsMap()) {
      r.expect_map(t, "analysis.threshold");
      r.require(t, "analysis.threshold", "relative", "a fraction f > 0 of the formation's size");
      spec.threshold.relative = r.positive(t["relative"], "analysis.threshold.relative", "a fraction f");
    } else {
      spec.threshold.absolute =
          r.positive(t, "analysis.threshold", "a max formation error (or {relative: f})");
    }
  }
  return spec;
}

/// runtime: how `cotrack node` runs on a real network (docs/runtime.md).
RuntimeSpec read_runtime(const Reader& r, const YAML::Node& node) {
  RuntimeSpec spec;
  if (!r.optional_map(node, "runtime")) return spec;
  if (node["gather"].IsDefined()) {
    const double g = r.number(node["gather"], "runtime.gather");
    if (!(g >= 0)) r.fail("runtime.gather", node["gather"], "expected a wait >= 0 seconds");
    spec.gather_s = g;
  }
  if (node["stale_after"].IsDefined())
    spec.stale_after_s = r.positive(node["stale_after"], "runtime.stale_after", "a silence (seconds)");
  if (node["odom_timeout"].IsDefined())
    spec.odom_timeout_s = r.positive(node["odom_timeout"], "runtime.odom_timeout", "a silence (seconds)");
  if (node["initial_branch"].IsDefined()) {
    const std::string b = r.text(node["initial_branch"], "runtime.initial_branch");
    if (b == "nearest-leader") spec.initial_branch = InitialBranch::nearest_leader;
    else if (b == "as-is") spec.initial_branch = InitialBranch::as_is;
    else
      r.fail("runtime.initial_branch", node["initial_branch"],
             "unknown branch \"" + b + "\"; expected nearest-leader or as-is");
  }
  spec.ros = read_ros_fleet(r, node["ros"]);
  if (node["accept_foreign"].IsDefined()) spec.accept_foreign = r.boolean(node["accept_foreign"], "runtime.accept_foreign");
  return spec;
}

/// safety: {radius} and arena: {x: [a, b], y: [c, d]} (reports only, analysis/bodies.hpp).
BodiesSpec read_bodies(const Reader& r, const YAML::Node& safety, const YAML::Node& arena) {
  BodiesSpec spec;
  if (r.optional_map(safety, "safety")) {
    r.require(safety, "safety", "radius", "the radius (m) of the disc each robot is");
    spec.safety_radius_m = r.positive(safety["radius"], "safety.radius", "a body radius (m)");
  }
  if (r.optional_map(arena, "arena")) {
    r.require(arena, "arena", "x", "the arena's x range [x_min, x_max] (m)");
    r.require(arena, "arena", "y", "the arena's y range [y_min, y_max] (m)");
    const auto range = [&](const char* axis) {
      const std::string key = std::string("arena.") + axis;
      const std::vector<double> v =
          r.numbers(arena[axis], key, {std::string(axis) + "_min", std::string(axis) + "_max"});
      if (!(v[0] < v[1]))
        r.fail(key, arena[axis], "expected " + std::string(axis) + "_min < " + axis + "_max, got [" +
                                     format_number(v[0]) + ", " + format_number(v[1]) + "]");
      return v;
    };
    const std::vector<double> x = range("x"), y = range("y");
    spec.arena = ArenaSpec{x[0], x[1], y[0], y[1]};
  }
  return spec;
}

// ---- imperfections ------------------------------------------------------------------

using ValueReader = std::function<double(const YAML::Node&, const std::string&)>;

/// A number (constant: lo == hi) or {uniform: [a, b]} with a <= b; `value` reads and checks
/// one number (the constant, a or b).
UniformRange read_range(const Reader& r, const YAML::Node& node, const std::string& key,
                        const std::string& what, const ValueReader& value) {
  if (node.IsScalar()) {
    const double v = value(node, key);
    return {v, v};
  }
  if (!node.IsMap())
    r.fail(key, node, "expected " + what + ": a number or {uniform: [a, b]}, got " + describe(node));
  r.expect_map(node, key);
  r.require(node, key, "uniform", "uniform: [a, b], the range a value is drawn from");
  const std::string ukey = key + ".uniform";
  const YAML::Node u = node["uniform"];
  if (!u.IsSequence() || u.size() != 2)
    r.fail(ukey, u, "expected a list of 2 numbers [a, b], got " + describe(u));
  const UniformRange range{value(u[0], item_key(ukey, 0)), value(u[1], item_key(ukey, 1))};
  if (range.lo > range.hi)
    r.fail(ukey, u, "expected a <= b in uniform: [a, b], got a = " + format_number(range.lo) +
                        " > b = " + format_number(range.hi));
  return range;
}

/// seed: an integer >= 0 (default 0).
std::uint64_t read_seed(const Reader& r, const YAML::Node& node) {
  if (!node.IsDefined()) return 0;
  return r.unsigned_integer(node, "seed", "the seed");
}

Compensation read_compensation(const Reader& r, const YAML::Node& node) {
  const std::vector<std::string> names = {"none", "leader"};
  const std::string name = r.text(node, "network.compensation");
  if (name == "none") return Compensation::none;
  if (name == "leader") return Compensation::leader;
  r.fail("network.compensation", node,
         "unknown compensation " + in_quotes(name) + suggestion(name, names) +
             "; expected one of " + join(names, ", "));
}

NetworkSpec read_network(const Reader& r, const YAML::Node& node) {
  NetworkSpec spec;
  if (!r.optional_map(node, "network")) return spec;
  const YAML::Node delay = node["delay"];
  if (delay.IsDefined())
    spec.delay_s = read_range(r, delay, "network.delay", "a delay in seconds",
                              [&](const YAML::Node& n, const std::string& k) {
                                return r.non_negative(n, k, "a delay (seconds)");
                              });
  const YAML::Node loss = node["loss"];
  if (loss.IsDefined()) {
    if (loss.IsScalar()) {
      spec.loss_model = LossModel::bernoulli;
      spec.loss_probability = r.probability(loss, "network.loss", "a loss probability per message");
    } else if (loss.IsMap()) {
      const std::string key = "network.loss";
      r.expect_map(loss, key);
      r.require(loss, key, "gilbert_elliott", "gilbert_elliott: {p_gb, p_bg, loss_good, loss_bad}");
      const std::string gkey = "network.loss.gilbert_elliott";
      const YAML::Node ge = loss["gilbert_elliott"];
      r.expect_map(ge, gkey);
      r.require(ge, gkey, "p_gb", "p_gb, the probability per message of going from good to bad");
      r.require(ge, gkey, "p_bg", "p_bg, the probability per message of going from bad to good");
      GilbertElliott& g = spec.gilbert_elliott;
      g.p_gb = r.probability(ge["p_gb"], gkey + ".p_gb", "P(good -> bad) per message");
      g.p_bg = r.probability(ge["p_bg"], gkey + ".p_bg", "P(bad -> good) per message");
      if (ge["loss_good"].IsDefined())
        g.loss_good = r.probability(ge["loss_good"], gkey + ".loss_good", "the loss in the good state");
      if (ge["loss_bad"].IsDefined())
        g.loss_bad = r.probability(ge["loss_bad"], gkey + ".loss_bad", "the loss in the bad state");
      spec.loss_model = LossModel::gilbert_elliott;
    } else {
      r.fail("network.loss", loss,
             "expected a loss probability in [0, 1] or {gilbert_elliott: {p_gb, p_bg, loss_good, "
             "loss_bad}}, got " + describe(loss));
    }
  }
  if (node["compensation"].IsDefined()) spec.compensation = read_compensation(r, node["compensation"]);
  return spec;
}

SensingNoise read_sensing(const Reader& r, const YAML::Node& node) {
  SensingNoise noise;
  if (!r.optional_map(node, "sensing")) return noise;
  const YAML::Node n = node["noise"];
  if (!n.IsDefined()) return noise;
  const std::string key = "sensing.noise";
  if (n.IsScalar()) {
    const double sigma = r.non_negative(n, key, "a noise sigma");
    return {sigma, sigma, sigma};
  }
  if (!n.IsMap())
    r.fail(key, n, "expected a noise sigma >= 0 for x, y and theta alike, or {x: s, y: s, theta: s}, "
                   "got " + describe(n));
  r.expect_map(n, key);
  if (n["x"].IsDefined()) noise.sigma_x = r.non_negative(n["x"], key + ".x", "a noise sigma (m)");
  if (n["y"].IsDefined()) noise.sigma_y = r.non_negative(n["y"], key + ".y", "a noise sigma (m)");
  if (n["theta"].IsDefined())
    noise.sigma_theta = r.non_negative(n["theta"], key + ".theta", "a noise sigma (rad)");
  return noise;
}

double read_phase(const Reader& r, const YAML::Node& n, const std::string& k) {
  return r.non_negative(n, k, "a clock phase (seconds)");
}

double read_drift(const Reader& r, const YAML::Node& n, const std::string& k) {
  const double v = r.number(n, k);
  if (!(std::abs(v) < 1e6))
    r.fail(k, n, "expected a clock drift in ppm with |drift| < 1e6 (the clock's period "
                 "T0*(1 + drift*1e-6) must stay positive), got " + Reader::shown(n, v));
  return v;
}

/// clocks: resolved to one RobotClock per robot (id order). A phase or drift given as a
/// range is drawn per robot from the seed by the simulator's rule (sim/clock_draws.hpp). An
/// entry of clocks.robots overrides what it names. The jitter must keep the samples in order:
/// 6 sigma < T0 (1 + drift 1e-6) / 2, drift being the robot's own or, when drawn, the lower
/// end of its range (so the verdict does not depend on the seed).
ClocksSpec read_clocks(const Reader& r, const YAML::Node& node, int n, const ControllerSpec& controller,
                       std::uint64_t seed) {
  ClocksSpec spec;
  if (!r.optional_map(node, "clocks")) return spec;
  if (controller.law == Law::continuous || controller.law == Law::kanayama)
    r.fail("clocks", node,
           std::string("clocks set the sampling instants of the sampled laws, but controller.law is ") +
               (controller.law == Law::continuous ? "continuous" : "kanayama without a period") +
               ", which does not sample; remove clocks or choose a sampled law");
  UniformRange phase, drift;
  double jitter = 0.0;
  if (node["phase"].IsDefined())
    phase = read_range(r, node["phase"], "clocks.phase", "a clock phase in seconds",
                       [&](const YAML::Node& v, const std::string& k) { return read_phase(r, v, k); });
  if (node["drift_ppm"].IsDefined())
    drift = read_range(r, node["drift_ppm"], "clocks.drift_ppm", "a clock drift in ppm",
                       [&](const YAML::Node& v, const std::string& k) { return read_drift(r, v, k); });
  if (node["jitter"].IsDefined())
    jitter = r.non_negative(node["jitter"], "clocks.jitter", "a jitter sigma (seconds)");

  spec.robots = draw_robot_clocks(n, phase, drift, jitter, seed);
  // Which key each robot's jitter and drift come from, for the ordering check below.
  std::vector<std::optional<std::size_t>> jitter_entry(static_cast<std::size_t>(n));  // in clocks.robots
  std::vector<double> worst_drift(static_cast<std::size_t>(n), drift.lo);

  const YAML::Node list = node["robots"];
  if (list.IsDefined()) {
    if (!list.IsSequence())
      r.fail("clocks.robots", list,
             "expected a list of per-robot clocks, each {id, phase, drift_ppm, jitter}, got " +
                 describe(list));
    std::vector<std::string> seen(static_cast<std::size_t>(n));  // id-1 → "clocks.robots[k] (line L)"
    for (std::size_t k = 0; k < list.size(); ++k) {
      const YAML::Node entry = list[k];
      const std::string key = item_key("clocks.robots", k);
      r.expect_map(entry, key);
      r.require(entry, key, "id", "the id of the robot whose clock this is, 1.." + std::to_string(n));
      const std::string id_key = key + ".id";
      const int id = r.integer(entry["id"], id_key, "a robot id");
      if (id < 1 || id > n)
        r.fail(id_key, entry["id"],
               "unknown robot id " + std::to_string(id) + "; the robots are 1.." + std::to_string(n));
      std::string& where = seen[static_cast<std::size_t>(id - 1)];
      if (!where.empty())
        r.fail(id_key, entry["id"],
               "duplicate clock for robot " + std::to_string(id) + " (also " + where + ")");
      where = key + " (line " + std::to_string(r.at(id_key, entry["id"]).line) + ")";
      const auto at = static_cast<std::size_t>(id - 1);
      RobotClock& c = spec.robots[at];
      if (entry["phase"].IsDefined()) c.phase_s = read_phase(r, entry["phase"], key + ".phase");
      if (entry["drift_ppm"].IsDefined()) {
        c.drift_ppm = read_drift(r, entry["drift_ppm"], key + ".drift_ppm");
        worst_drift[at] = c.drift_ppm;
      }
      if (entry["jitter"].IsDefined()) {
        c.jitter_s = r.non_negative(entry["jitter"], key + ".jitter", "a jitter sigma (seconds)");
        jitter_entry[at] = k;
      }
    }
  }
  for (int i = 1; i <= n; ++i) {
    const auto at = static_cast<std::size_t>(i - 1);
    const double own_period = controller.period_s * (1.0 + worst_drift[at] * 1e-6);
    const double sigma = spec.robots[at].jitter_s;
    if (!(6.0 * sigma < own_period / 2.0))
      r.fail(jitter_entry[at] ? item_key("clocks.robots", *jitter_entry[at]) + ".jitter" : "clocks.jitter",
             jitter_entry[at] ? list[*jitter_entry[at]]["jitter"] : node["jitter"],
             "jitter " + format_number(sigma) + " s could reorder robot " + std::to_string(i) +
                 "'s samples: expected 6*jitter < T0*(1 + drift*1e-6)/2 = " +
                 format_number(own_period / 2.0) + " s (T0 = " +
                 format_number(controller.period_s) + " s, drift " +
                 format_number(worst_drift[at]) + " ppm), i.e. jitter < " +
                 format_number(own_period / 12.0) + " s");
  }
  return spec;
}

/// The name also names the output folder (cotrack-out/<name>), so it must be one plain
/// path component: no separators, not "." or "..", on one line.
std::string read_name(const Reader& r, const YAML::Node& node) {
  std::string name = r.text(node, "name");
  if (name.find_first_of("/\\") != std::string::npos || name == "." || name == ".." ||
      has_control_characters(name))
    r.fail("name", node,
           "expected a name usable as a folder name (no '/', '\\', line breaks, not '.' or "
           "'..'), got " + in_quotes(name));
  return name;
}

}  // namespace

Scenario read_scenario(const Reader& r, const YAML::Node& root, const std::string& source) {
  r.expect_map(root, "");
  r.require(root, "", "name", "a name for the scenario");
  r.require(root, "", "leader", "a map with pose, v, omega");
  r.require(root, "", "robots", "a list of robots, each {id, pose, offset}");
  r.require(root, "", "graph", "a map with edges");
  r.require(root, "", "controller", "a map with law, kv, komega, period");
  r.require(root, "", "simulation", "a map with t_final");
  std::string name = read_name(r, root["name"]);
  LeaderReference leader = read_leader(r, root["leader"]);
  std::vector<RobotSpec> robots = read_robots(r, root["robots"]);
  const int n = static_cast<int>(robots.size());
  GraphSection graph = read_graph(r, root["graph"], n);
  auto [controller, period] = read_controller(r, root["controller"]);
  const SimulationSpec simulation = read_simulation(r, root["simulation"], period);
  const AnalysisSpec analysis = read_analysis(r, root["analysis"]);
  const std::uint64_t seed = read_seed(r, root["seed"]);
  Imperfections imperfections;
  imperfections.network = read_network(r, root["network"]);
  if (!controller.trigger.periodic() && controller.trigger.predictor == TriggerPredictor::hold &&
      imperfections.network.compensation == Compensation::leader)
    r.fail("controller.trigger.predictor", root["controller"]["trigger"],
           "receivers that compensate (network.compensation: leader) advance what they hold, so they would not "
           "latch the hold prediction; use predictor: leader");
  imperfections.noise = read_sensing(r, root["sensing"]);
  imperfections.clocks = read_clocks(r, root["clocks"], n, controller, seed);
  imperfections.schedule = std::move(graph.schedule);
  if (is_kanayama(controller.law) && !imperfections.schedule.is_static())
    r.fail("graph.schedule", root["graph"]["schedule"],
           "Kanayama's law hears the leader directly at every robot and uses no graph, so a graph "
           "schedule cannot act on it; remove graph.schedule or choose one of the paper's laws");
  RuntimeSpec runtime = read_runtime(r, root["runtime"]);
  if (root["drive"].IsDefined()) {  // the fleet's default base; robots[k].drive overrides it
    const DriveSpec fleet = read_drive(r, root["drive"], "drive");
    for (RobotSpec& robot : robots)
      if (!robot.drive) robot.drive = fleet;
  }
  BodiesSpec bodies = read_bodies(r, root["safety"], root["arena"]);
  return Scenario{std::move(name), std::move(leader), std::move(robots), std::move(graph.graph),
                  controller, simulation, analysis, std::move(imperfections), seed, source,
                  std::move(runtime), std::move(bodies)};
}

}  // namespace cotrack::io_internal
