#pragma once
// What a run's differential-drive bases and bodies did, for summary.json (`drive`, `bodies`;
// docs/outputs.md) and the lines `cotrack run` prints.
//
//   "drive": {
//     "leader_demand": null | {robot, t_s, v0, omega0, requested_rad_s, limit_rad_s, robots},
//     "robots": [{robot, preset, wheel_radius_m, axle_length_m, max_wheel_speed_rad_s,
//                 saturation, saturated_fraction, saturated_time_s,
//                 max_requested_wheel_speed_rad_s, max_requested_at_s}, …]
//   }
//   "bodies": {
//     "min_distance_m", "min_distance_at_s", "min_distance_pair": [i, j],
//     "safety_radius_m", "close_approaches": {count, first_time_s, first_pair, list: […]},
//     "arena": {x: [a, b], y: [c, d], time_outside_s: [robot 1, …]}
//   }

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "cotrack/analysis/bodies.hpp"
#include "cotrack/analysis/drive_metrics.hpp"
#include "cotrack/sim/scenario.hpp"

namespace cotrack {

nlohmann::ordered_json drive_json(const Scenario& scenario, const std::vector<RobotDriveSummary>& robots,
                                  const std::optional<LeaderDemand>& leader);

nlohmann::ordered_json bodies_json(const BodiesSummary& bodies);

/// One line (no "cotrack: " prefix, no newline): the leader asks for more than a drive gives.
std::string leader_demand_warning(const LeaderDemand& demand);

/// A few lines for the terminal (empty when the scenario has no drive / no safety or arena).
std::string drive_block(const std::vector<RobotDriveSummary>& robots);
std::string bodies_block(const BodiesSummary& bodies);

}  // namespace cotrack
