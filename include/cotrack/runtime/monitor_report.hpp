#pragma once
// What `cotrack monitor` writes: each alarm as a JSON line (--events) and the run's summary
// (--report) — samples, limits, the final errors, each sender's jitter, intervals, latencies
// and ages, per edge what the monitor heard of its sender, alarms per rule.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cotrack/runtime/fleet_monitor.hpp"
#include "cotrack/runtime/monitor_process.hpp"
#include "cotrack/sim/scenario.hpp"

namespace cotrack::runtime {

/// {t_s, robot, rule, value, limit}.
nlohmann::ordered_json to_json(const MonitorEvent& event);

/// The summary of a monitored run (`sim_time`: the fleet followed rt/clock); `failed`: a
/// --fail-on rule fired.
nlohmann::ordered_json monitor_report_json(const Scenario& scenario, bool sim_time, const FleetMonitor& monitor,
                                           const MonitorOutcome& outcome, const std::vector<std::string>& fail_on,
                                           bool failed);

}  // namespace cotrack::runtime
