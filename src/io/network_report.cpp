#include "cotrack/io/network_report.hpp"

#include <fmt/format.h>

namespace cotrack {

std::vector<std::string> imperfection_keys(const Imperfections& m) {
  std::vector<std::string> keys;
  if (m.network.has_delay()) keys.emplace_back("network.delay");
  if (m.network.has_loss()) keys.emplace_back("network.loss");
  if (m.network.compensation != Compensation::none) keys.emplace_back("network.compensation");
  if (m.noise.any()) keys.emplace_back("sensing.noise");
  if (!m.clocks.ideal()) keys.emplace_back("clocks");
  if (!m.schedule.is_static()) keys.emplace_back("graph.schedule");
  return keys;
}

namespace {

nlohmann::ordered_json traffic_json(const NodeTraffic& t) {
  return {{"sent", t.sent},           {"delivered", t.delivered}, {"lost", t.lost},
          {"samples", t.samples},     {"latched", t.latched},     {"mean_age_s", t.mean_age_s},
          {"max_age_s", t.max_age_s}};
}

}  // namespace

nlohmann::ordered_json network_json(const Scenario& scenario, const SimulationReport& r) {
  nlohmann::ordered_json nodes = nlohmann::ordered_json::array();
  for (std::size_t n = 0; n < r.nodes.size(); ++n) {
    nlohmann::ordered_json j = {{"node", n}};
    j.update(traffic_json(r.nodes[n]));
    nodes.push_back(j);
  }
  nlohmann::ordered_json gaps = nlohmann::ordered_json::array();
  for (const auto& [a, b] : r.intervals_without_spanning_tree) gaps.push_back({a, b});
  nlohmann::ordered_json j = {{"imperfections", imperfection_keys(scenario.imperfections)},
                              {"seed", scenario.seed},
                              {"total", traffic_json(r.total)},
                              {"nodes", nodes},
                              {"time_without_spanning_tree_s", r.time_without_spanning_tree_s},
                              {"intervals_without_spanning_tree", gaps}};
  const TriggerSpec& tr = scenario.controller.trigger;
  if (!tr.periodic()) {  // event-triggered broadcasting (control/trigger.hpp)
    nlohmann::ordered_json per = nlohmann::ordered_json::array();
    for (std::size_t n = 1; n < r.nodes.size(); ++n)
      per.push_back({{"robot", n}, {"broadcasts", r.nodes[n].broadcasts}, {"suppressed", r.nodes[n].suppressed}});
    j["trigger"] = {{"rule", "threshold"},
                    {"c0", tr.c0},
                    {"c1", tr.c1},
                    {"alpha", tr.alpha},
                    {"predictor", tr.predictor == TriggerPredictor::leader ? "leader" : "hold"},
                    {"broadcasts", r.total.broadcasts},
                    {"suppressed", r.total.suppressed},
                    {"robots", per}};
  }
  return j;
}

std::string network_block(const Scenario& scenario, const SimulationReport& r) {
  const std::vector<std::string> keys = imperfection_keys(scenario.imperfections);
  std::string trigger;
  if (!scenario.controller.trigger.periodic()) {
    const std::uint64_t all = r.total.broadcasts + r.total.suppressed;
    trigger = fmt::format("  trigger: {} of {} robot samples broadcast ({:.1f} %), {} messages sent in all\n",
                          r.total.broadcasts, all, all ? 100.0 * static_cast<double>(r.total.broadcasts) /
                                                             static_cast<double>(all)
                                                       : 0.0,
                          r.total.sent);
  }
  if (keys.empty()) return trigger;
  std::string on;
  for (const std::string& k : keys) on += (on.empty() ? "" : ", ") + k;
  const NodeTraffic& t = r.total;
  const double loss = t.sent ? static_cast<double>(t.lost) / static_cast<double>(t.sent) : 0.0;
  std::string out = fmt::format("  network ({}; seed {}):\n", on, scenario.seed);
  out += fmt::format("    messages sent {}, delivered {}, lost {} ({:.1f} %)\n", t.sent, t.delivered, t.lost,
                     100 * loss);
  out += fmt::format("    samples {}, messages latched {}, age of latched data mean {:.4g} s, max {:.4g} s\n",
                     t.samples, t.latched, t.mean_age_s, t.max_age_s);
  if (!scenario.imperfections.schedule.is_static())
    out += fmt::format("    without a spanning tree from the leader: {:.4g} s in {} interval(s)\n",
                       r.time_without_spanning_tree_s, r.intervals_without_spanning_tree.size());
  return out + trigger;
}

}  // namespace cotrack
