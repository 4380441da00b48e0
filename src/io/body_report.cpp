#include "cotrack/io/body_report.hpp"

#include <fmt/format.h>

#include <algorithm>

namespace cotrack {

using json = nlohmann::ordered_json;

nlohmann::ordered_json drive_json(const Scenario& s, const std::vector<RobotDriveSummary>& robots,
                                  const std::optional<LeaderDemand>& leader) {
  json list = json::array();
  for (const RobotDriveSummary& r : robots) {
    const DriveSpec& d = *s.robots[static_cast<std::size_t>(r.id - 1)].drive;
    list.push_back({{"robot", r.id},
                    {"preset", d.preset.empty() ? json(nullptr) : json(d.preset)},
                    {"wheel_radius_m", d.wheel_radius_m},
                    {"axle_length_m", d.axle_length_m},
                    {"max_wheel_speed_rad_s", d.max_wheel_speed_rad_s},
                    {"saturation", saturation_name(d.saturation)},
                    {"saturated_fraction", r.saturated_fraction},
                    {"saturated_time_s", r.saturated_time_s},
                    {"max_requested_wheel_speed_rad_s", r.max_requested_wheel_speed_rad_s},
                    {"max_requested_at_s", r.max_requested_at_s}});
  }
  json demand = nullptr;
  if (leader)
    demand = {{"robot", leader->robot},         {"t_s", leader->t_s},
              {"v0", leader->v0},               {"omega0", leader->omega0},
              {"requested_rad_s", leader->requested_rad_s}, {"limit_rad_s", leader->limit_rad_s},
              {"robots", leader->robots}};
  return {{"leader_demand", demand}, {"robots", list}};
}

nlohmann::ordered_json bodies_json(const BodiesSummary& b) {
  json j = json::object();
  j["min_distance_m"] = b.min_distance_m ? json(*b.min_distance_m) : json(nullptr);
  j["min_distance_at_s"] = b.min_distance_m ? json(b.min_distance_at_s) : json(nullptr);
  j["min_distance_pair"] = b.min_distance_m ? json::array({b.min_pair_i, b.min_pair_j}) : json(nullptr);
  if (b.safety_radius_m) {
    json list = json::array();
    for (const CloseApproach& c : b.approaches)
      list.push_back({{"pair", {c.i, c.j}},
                      {"from_s", c.from_s},
                      {"to_s", c.to_s ? json(*c.to_s) : json(nullptr)},
                      {"min_distance_m", c.min_distance_m},
                      {"min_at_s", c.min_at_s}});
    const bool any = !b.approaches.empty();
    j["safety_radius_m"] = *b.safety_radius_m;
    j["close_approaches"] = {{"count", b.approaches.size()},
                             {"first_time_s", any ? json(b.approaches.front().from_s) : json(nullptr)},
                             {"first_pair", any ? json::array({b.approaches.front().i, b.approaches.front().j})
                                                : json(nullptr)},
                             {"list", list}};
  }
  if (b.arena)
    j["arena"] = {{"x", {b.arena->x_min, b.arena->x_max}},
                  {"y", {b.arena->y_min, b.arena->y_max}},
                  {"time_outside_s", b.time_outside_s}};
  return j;
}

std::string leader_demand_warning(const LeaderDemand& d) {
  std::string robots;
  for (int i : d.robots) robots += (robots.empty() ? "" : ", ") + std::to_string(i);
  return fmt::format(
      "warning: the leader asks for more than the robots' drives give: at t = {:.6g} s, (v0, omega0) = ({:.6g} m/s, "
      "{:.6g} rad/s) needs a wheel at {:.6g} rad/s on robot {}'s base, whose limit is {:.6g} rad/s (exceeded for "
      "robot{} {}); the formation saturates there whatever the law",
      d.t_s, d.v0, d.omega0, d.requested_rad_s, d.robot, d.limit_rad_s, d.robots.size() == 1 ? "" : "s", robots);
}

std::string drive_block(const std::vector<RobotDriveSummary>& robots) {
  if (robots.empty()) return {};
  std::string out = "  drive (saturated fraction of the run, largest wheel speed asked for):\n";
  for (const RobotDriveSummary& r : robots)
    out += fmt::format("    robot {:<3} saturated {:6.2f} % ({:.4g} s), max wheel speed asked {:.4g} rad/s at t = {:.4g} s\n",
                       r.id, 100 * r.saturated_fraction, r.saturated_time_s, r.max_requested_wheel_speed_rad_s,
                       r.max_requested_at_s);
  return out;
}

std::string bodies_block(const BodiesSummary& b) {
  if (!b.safety_radius_m && !b.arena) return {};
  std::string out = "  bodies:\n";
  if (b.min_distance_m)
    out += fmt::format("    min distance {:.4g} m between robots {} and {} at t = {:.4g} s\n", *b.min_distance_m,
                       b.min_pair_i, b.min_pair_j, b.min_distance_at_s);
  if (b.safety_radius_m) {
    if (b.approaches.empty())
      out += fmt::format("    no close approach (distance < 2 x {} m)\n", *b.safety_radius_m);
    else
      out += fmt::format("    {} close approach{} (distance < 2 x {} m), the first at t = {:.4g} s: robots {} and {}\n",
                         b.approaches.size(), b.approaches.size() == 1 ? "" : "es", *b.safety_radius_m,
                         b.approaches.front().from_s, b.approaches.front().i, b.approaches.front().j);
  }
  if (b.arena) {
    std::string list;
    for (std::size_t i = 0; i < b.time_outside_s.size(); ++i)
      list += fmt::format("{}{}: {:.4g} s", i ? ", " : "", i + 1, b.time_outside_s[i]);
    out += "    outside the arena: " + list + "\n";
  }
  return out;
}

}  // namespace cotrack
