#include "cotrack/sim/active_graph.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "cotrack/sim/channel.hpp"

namespace cotrack {

namespace {

std::vector<std::pair<double, std::vector<Edge>>> mode_segments(const GraphSchedule& s, double t_final) {
  std::vector<std::pair<double, std::vector<Edge>>> out;
  const double period = s.repeat_s.value_or(HUGE_VAL);
  for (std::int64_t cycle = 0;; ++cycle) {
    const double base = std::isfinite(period) ? static_cast<double>(cycle) * period : 0.0;
    if (base >= t_final && cycle > 0) break;
    for (const GraphMode& m : s.modes) {
      const double from = base + m.from_s;
      if (from >= t_final && !(from == 0.0)) break;
      out.emplace_back(from, m.edges);
    }
    if (!std::isfinite(period)) break;
  }
  return out;
}

std::vector<std::pair<double, std::vector<Edge>>> failure_segments(const Digraph& base, const LinkFailures& f,
                                                                    std::uint64_t seed, double t_final) {
  // Every edge's switching times, then one segment between consecutive switches.
  const std::vector<Edge>& edges = base.edges();
  std::map<double, std::vector<std::pair<std::size_t, bool>>> switches;  // time → (edge, up)
  for (std::size_t e = 0; e < edges.size(); ++e) {
    const std::uint64_t key = (static_cast<std::uint64_t>(edges[e].from) << 32) | static_cast<std::uint32_t>(edges[e].to);
    double t = 0.0;
    bool up = true;
    for (std::int64_t n = 0;; ++n) {
      const double mean = up ? f.mean_up_s : f.mean_down_s;
      t += -mean * std::log(1.0 - channel_uniform(seed, DrawStream::link, key, 0, n));
      if (!(t < t_final)) break;
      up = !up;
      switches[t].push_back({e, up});
    }
  }
  std::vector<bool> state(edges.size(), true);
  auto current = [&] {
    std::vector<Edge> on;
    for (std::size_t e = 0; e < edges.size(); ++e)
      if (state[e]) on.push_back(edges[e]);
    return on;
  };
  std::vector<std::pair<double, std::vector<Edge>>> out{{0.0, current()}};
  for (const auto& [t, list] : switches) {
    for (const auto& [e, up] : list) state[e] = up;
    out.emplace_back(t, current());
  }
  return out;
}

}  // namespace

ActiveGraph::ActiveGraph(const Digraph& base, const GraphSchedule& schedule, std::uint64_t seed, double t_final_s) {
  std::vector<std::pair<double, std::vector<Edge>>> parts;
  if (!schedule.modes.empty()) parts = mode_segments(schedule, t_final_s);
  else if (schedule.link_failures) parts = failure_segments(base, *schedule.link_failures, seed, t_final_s);
  if (parts.empty()) {
    segments_.push_back({0.0, base});
  } else {
    for (auto& [from, edges] : parts) segments_.push_back({from, Digraph(base.num_robots(), std::move(edges))});
  }
  for (std::size_t s = 0; s < segments_.size(); ++s) {
    if (segments_[s].graph.has_spanning_tree_from_leader()) continue;
    const double to = s + 1 < segments_.size() ? segments_[s + 1].from_s : t_final_s;
    if (!no_tree_.empty() && no_tree_.back().second == segments_[s].from_s) no_tree_.back().second = to;
    else no_tree_.emplace_back(segments_[s].from_s, to);
  }
}

std::size_t ActiveGraph::segment_at(double t) const noexcept {
  auto it = std::upper_bound(segments_.begin(), segments_.end(), t,
                             [](double x, const Segment& s) { return x < s.from_s; });
  return it == segments_.begin() ? 0 : static_cast<std::size_t>(it - segments_.begin()) - 1;
}

double ActiveGraph::time_without_spanning_tree() const noexcept {
  double total = 0.0;
  for (const auto& [a, b] : no_tree_) total += b - a;
  return total;
}

}  // namespace cotrack
