#include "cotrack/runtime/launch_report.hpp"

#include <algorithm>

namespace cotrack::runtime {
namespace {

using Json = nlohmann::ordered_json;

Json json_of(const std::optional<double>& v) { return v ? Json(*v) : Json(nullptr); }

void worst(double& into, const std::optional<double>& v) {
  if (v) into = std::max(into, *v);
}

}  // namespace

std::string latencies_clock(const std::string& clock) { return clock.rfind("sim", 0) == 0 ? "sim" : "system"; }

NodeTotals node_totals(const std::vector<NodeReport>& nodes) {
  NodeTotals t;
  for (const NodeReport& r : nodes) {
    worst(t.odom_to_cmd_vel_p50_s, r.odom_to_cmd_vel_p50_s);
    worst(t.odom_to_cmd_vel_p99_s, r.odom_to_cmd_vel_p99_s);
    worst(t.sample_jitter_p99_s, r.sample_jitter_p99_s);
    worst(t.latch_lag_p99_s, r.latch_lag_p99_s);
    t.received += r.received;
    t.dropped += r.dropped;
    t.missed_at_latch += r.missed;
    t.samples += r.samples;
    t.foreign_writers += r.foreign_writers;
    t.refused_foreign += r.refused_foreign;
    t.refused_implausible += r.refused_ahead + r.refused_jump;
    t.nodes_under_sched_fifo += r.realtime ? 1 : 0;
    t.control_threads = std::max(t.control_threads, r.control_threads);
    t.nodes_with_sched_slice += r.sched_slice_s > 0 ? 1 : 0;
  }
  return t;
}

Json to_json(const LaunchReport& r) {
  const NodeTotals t = node_totals(r.nodes);
  auto plant_count = [&](const char* key) -> std::uint64_t {
    if (!r.plant.is_object() || !r.plant.contains(key) || !r.plant[key].is_number_integer()) return std::uint64_t{0};
    return static_cast<std::uint64_t>(std::max<std::int64_t>(0, r.plant[key].get<std::int64_t>()));
  };
  Json heard = Json::array();
  for (const OdometryHeardSummary& h : r.odometry_heard)
    heard.push_back({{"node", h.node}, {"messages", h.messages}, {"first_t_s", json_of(h.first_t_s)},
                     {"last_t_s", json_of(h.last_t_s)}});
  Json faults = Json::array();
  for (const LaunchReport::Fault& f : r.faults)
    faults.push_back({{"robot", f.planned.robot}, {"t_s", f.planned.t_s},
                      {"action", f.planned.restart ? "restart" : "kill"}, {"done", f.done}});
  Json commands = Json::array();
  for (const LaunchReport::Command& c : r.commands)
    commands.push_back({{"t_s", c.planned.t_s}, {"command", c.planned.text.substr(c.planned.text.find('=') + 1)},
                        {"ran_at_s", json_of(c.ran_at_s)}, {"status", c.status}});
  Json nodes = Json::array();
  for (const NodeReport& n : r.nodes) nodes.push_back(to_json(n));
  return {{"clock", r.clock},
          {"command_rate_hz", r.command_rate_hz},
          {"odom_lead_s", json_of(r.odom_lead_s)},
          {"duration_s", r.duration_s},
          {"ended", r.ended},
          {"outputs", r.outputs},
          {"deviation_from_simulation_m", r.deviation_from_simulation_m},
          {"reference", r.reference},
          {"messages", {{"received", t.received}, {"dropped", t.dropped}, {"missed_at_latch", t.missed_at_latch},
                        {"samples", t.samples},
                        // Foreign writers found by the nodes (broadcasts) and the plant (cmd_vel),
                        // their samples dropped, broadcasts refused as implausible.
                        {"foreign_writers", t.foreign_writers + plant_count("foreign_writers")},
                        {"refused_foreign", t.refused_foreign + plant_count("refused_foreign")},
                        {"refused_implausible", t.refused_implausible}}},
          // The clock the latencies and jitter below are measured on: "sim" (the fleet's
          // /clock, so a lockstep run reads 0) or "system" (wall time).
          {"latencies_clock", latencies_clock(r.clock)},
          {"odom_to_cmd_vel_p50_s", t.odom_to_cmd_vel_p50_s},
          {"odom_to_cmd_vel_p99_s", t.odom_to_cmd_vel_p99_s},
          {"sample_jitter_p99_s", t.sample_jitter_p99_s},
          {"latch_lag_p99_s", t.latch_lag_p99_s},
          {"rt_priority", r.rt_priority},
          {"nodes_per_process", r.nodes_per_process},
          {"layout", r.layout},
          {"nodes_under_sched_fifo", t.nodes_under_sched_fifo},
          {"control_threads", t.control_threads},
          {"sched_slice_s", r.sched_slice_s},
          {"nodes_with_sched_slice", t.nodes_with_sched_slice},
          {"cpu_latency_us", r.cpu_latency_us ? Json(*r.cpu_latency_us) : Json(nullptr)},
          {"leader", r.leader},
          {"plant", r.plant},
          {"odometry_heard", heard},
          {"faults", faults},
          {"commands", commands},
          {"nodes", nodes}};
}

}  // namespace cotrack::runtime
