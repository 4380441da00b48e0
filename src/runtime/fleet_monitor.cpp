#include "cotrack/runtime/fleet_monitor.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>

#include "cotrack/analysis/run_metrics.hpp"
#include "cotrack/analysis/follower_errors.hpp"
#include "cotrack/model/pose.hpp"
#include "cotrack/sim/run_contract.hpp"

namespace cotrack::runtime {
namespace {
constexpr double kTimeEps = 1e-9;  // stamps are integer nanoseconds: equal within this
}  // namespace

bool is_monitor_rule(const std::string& name) noexcept {
  for (const char* r : kMonitorRules)
    if (name == r) return true;
  return false;
}

MonitorLimits MonitorLimits::of(const Scenario& s) {
  const double T0 = s.controller.period_s;
  return MonitorLimits{T0, s.runtime.stale_after(T0), s.runtime.gather(T0), s.simulation.divergence_bound};
}

FleetMonitor::FleetMonitor(const Scenario& scenario, const MonitorLimits& limits, const TheoryOptions& theory)
    : scenario_(scenario), limits_(limits), tracks_(static_cast<std::size_t>(scenario.num_robots() + 1)) {
  if (!(limits.period_s > 0) || !(limits.stale_after_s > 0) || !(limits.sampling_tolerance_s >= 0) ||
      !(limits.error_limit > 0))
    throw std::invalid_argument("FleetMonitor: limits must be positive");
  std::set<int> from;
  for (const Edge& e : scenario.graph.edges()) from.insert(e.from);
  senders_.assign(from.begin(), from.end());
  state_.resize(senders_.size());
  for (int j : senders_) stats_.push_back(SenderStats{.robot = j});
  theory_ = std::make_unique<MonitorTheory>(scenario, senders_, theory);
}

std::size_t FleetMonitor::sender_index(int robot) const {
  const auto it = std::lower_bound(senders_.begin(), senders_.end(), robot);
  return it != senders_.end() && *it == robot ? static_cast<std::size_t>(it - senders_.begin()) : senders_.size();
}

void FleetMonitor::on_odometry(int node, double t_s, double x, double y, double wrapped_yaw, const Velocity& u) {
  if (node < 0 || static_cast<std::size_t>(node) >= tracks_.size()) return;
  tracks_[static_cast<std::size_t>(node)].add(t_s, x, y, wrapped_yaw, u);
}

bool FleetMonitor::on_broadcast(int robot, std::int64_t k, double stamp_s, double taken_s,
                                std::optional<double> age_s) {
  const std::size_t i = sender_index(robot);
  if (i == senders_.size() || !std::isfinite(stamp_s)) return false;
  SenderState& st = state_[i];
  SenderStats& stats = stats_[i];
  if (st.last_k && k <= *st.last_k) return false;
  const double T0 = limits_.period_s;
  std::optional<double> interval;
  stats.broadcasts++;
  stats.offsets_s.push_back(stamp_s - static_cast<double>(k) * T0);
  if (std::isfinite(taken_s)) stats.latencies_s.push_back(taken_s - stamp_s);
  if (st.last_k && st.last_stamp) {
    if (k == *st.last_k + 1) {
      interval = stamp_s - *st.last_stamp;
      stats.intervals_s.push_back(*interval);
      const double off = std::abs(*interval - T0);
      if (off > limits_.sampling_tolerance_s + kTimeEps) {
        ++sampling_violations_;
        if (!st.sampling_bad) {
          st.sampling_bad = true;
          MonitorEvent e{stamp_s, robot, "sampling", off, limits_.sampling_tolerance_s, {}};
          events_.push_back(e);
          pending_.push_back(e);
        }
      } else {
        st.sampling_bad = false;
      }
    } else {
      stats.gaps += static_cast<std::uint64_t>(k - *st.last_k - 1);
    }
  }
  {
    std::vector<MonitorEvent> fired;
    theory_->on_broadcast(i, k, stamp_s, interval, age_s.value_or(taken_s - stamp_s), fired);
    events_.insert(events_.end(), fired.begin(), fired.end());
    pending_.insert(pending_.end(), fired.begin(), fired.end());
  }
  st.last_k = k;
  st.last_stamp = stamp_s;
  stats.last_stamp_s = stamp_s;
  st.pending.push_back(stamp_s);
  return true;
}

void FleetMonitor::on_foreign(double t_s, int robot, const std::string& topic, std::string detail) {
  ++foreign_violations_;
  const std::uint64_t on_topic = ++foreign_by_topic_[topic];
  MonitorEvent e{t_s, robot, "foreign", static_cast<double>(on_topic), 0.0, std::move(detail)};
  events_.push_back(e);
  pending_.push_back(std::move(e));
}

void FleetMonitor::on_command(int robot, double t_s, const Velocity& command) {
  std::vector<MonitorEvent> fired;
  theory_->on_command(robot, t_s, command, fired);
  events_.insert(events_.end(), fired.begin(), fired.end());
  pending_.insert(pending_.end(), fired.begin(), fired.end());
}

void FleetMonitor::fire(std::vector<MonitorEvent>& out, MonitorEvent e) {
  events_.push_back(e);
  out.push_back(std::move(e));
}

std::uint64_t FleetMonitor::violations(const std::string& rule) const {
  if (rule == "stale") return stale_violations_;
  if (rule == "sampling") return sampling_violations_ + theory_->violations(rule);
  if (rule == "error") return error_violations_;
  if (rule == "foreign") return foreign_violations_;
  return theory_->violations(rule);
}

std::vector<MonitorEvent> FleetMonitor::advance(double until_s, const std::function<void(const MonitorSample&)>& on_sample) {
  std::vector<MonitorEvent> out;
  out.swap(pending_);
  const std::size_t n = tracks_.size();
  std::vector<Pose> world(n), shifted(n);
  std::vector<Velocity> inputs(n);
  for (;;) {
    const double t = static_cast<double>(next_k_) * limits_.period_s;  // k·T0, never accumulated
    if (t > until_s + kTimeEps) break;
    // Covered by every node's odometry? Not yet: wait. Before a node's first message: skip.
    bool wait = false, skip = false;
    for (const OdometryTrack& tr : tracks_) {
      const auto& h = tr.heard();
      if (h.empty() || h.back().t < t - 1e-6) wait = true;
      else if (h.front().t > t + 1e-6) skip = true;
    }
    if (wait && !skip) break;
    ++next_k_;
    for (std::size_t r = 0; r < n && !skip; ++r) {
      const std::optional<HeardOdometry> h = tracks_[r].at(t);
      if (!h) {
        skip = true;
        break;
      }
      world[r] = h->pose;
      inputs[r] = h->u;
      shifted[r] = r == 0 ? h->pose : shift_by_offset(h->pose, scenario_.robots[r - 1].offset);
    }
    if (skip) {
      ++skipped_;
      continue;
    }
    const Sample sample{t, world, shifted, inputs, inputs};
    MonitorSample ms;
    ms.t = t;
    ms.max_error = max_formation_error(shifted);
    std::size_t worst = 1;
    double worst_norm = -1;
    for (std::size_t i = 1; i < n; ++i) {
      ms.errors.push_back(errors_at(sample, i).error);
      const double e = formation_error_norm(ms.errors.back());
      if (e > worst_norm) worst_norm = e, worst = i;
    }
    ++samples_;
    peak_error_ = std::max(peak_error_, ms.max_error);
    // error
    if (!(ms.max_error <= limits_.error_limit)) {
      ++error_violations_;
      if (!error_high_) {
        error_high_ = true;
        fire(out, {t, scenario_.robots[worst - 1].id, "error", ms.max_error, limits_.error_limit, {}});
      }
    } else {
      error_high_ = false;
    }
    // stale, and each sender's message age at t_k
    for (std::size_t i = 0; i < senders_.size(); ++i) {
      SenderState& st = state_[i];
      while (!st.pending.empty() && st.pending.front() <= t + kTimeEps) {
        st.newest_at_sample = st.pending.front();
        st.pending.pop_front();
      }
      const double age = t - st.newest_at_sample.value_or(0.0);
      stats_[i].max_age_s = std::max(stats_[i].max_age_s, age);
      if (age > limits_.stale_after_s + kTimeEps) {
        ++stale_violations_;
        if (!st.stale) {
          st.stale = true;
          fire(out, {t, senders_[i], "stale", age, limits_.stale_after_s, {}});
        }
      } else {
        st.stale = false;
      }
    }
    {
      std::vector<MonitorEvent> fired;
      theory_->on_sample(next_k_ - 1, sample, ms.max_error, fired);
      for (MonitorEvent& e : fired) fire(out, std::move(e));
    }
    if (on_sample) on_sample(ms);
    last_ = std::move(ms);
  }
  return out;
}

}  // namespace cotrack::runtime
