#include "cotrack/analysis/drive_metrics.hpp"

#include <algorithm>
#include <utility>
#include <cmath>

#include "cotrack/sim/output_schedule.hpp"

namespace cotrack {

DriveMetrics::DriveMetrics(std::vector<const DriveSpec*> drives)
    : drives_(std::move(drives)), robots_(drives_.size()), saturated_now_(drives_.size(), 0) {
  for (std::size_t i = 0; i < robots_.size(); ++i) robots_[i].id = static_cast<int>(i + 1);
}

DriveMetrics DriveMetrics::of(const Scenario& s) {
  std::vector<const DriveSpec*> drives;
  for (const RobotSpec& r : s.robots) drives.push_back(r.drive ? &*r.drive : nullptr);
  return DriveMetrics(std::move(drives));
}

void DriveMetrics::add(double t, std::span<const Velocity> commanded) {
  if (t_last_) {  // the last output's state held until now
    const double dt = t - *t_last_;
    for (std::size_t i = 0; i < robots_.size(); ++i)
      if (saturated_now_[i]) robots_[i].saturated_time_s += dt;
  } else {
    t_first_ = t;
  }
  t_last_ = t;
  for (std::size_t i = 0; i < robots_.size() && i + 1 < commanded.size(); ++i) {
    const DriveSpec* d = drives_[i];
    if (!d) continue;
    const double w = requested_wheel_speed(*d, commanded[i + 1]);  // (D3)
    saturated_now_[i] = w > d->max_wheel_speed_rad_s;
    RobotDriveSummary& r = robots_[i];
    if (w > r.max_requested_wheel_speed_rad_s || t == *t_first_)
      r.max_requested_wheel_speed_rad_s = w, r.max_requested_at_s = t;
  }
}

std::vector<RobotDriveSummary> DriveMetrics::summary() const {
  std::vector<RobotDriveSummary> out;
  const double span = t_first_ ? *t_last_ - *t_first_ : 0.0;
  for (std::size_t i = 0; i < robots_.size(); ++i) {
    if (!drives_[i]) continue;
    RobotDriveSummary r = robots_[i];
    r.saturated_fraction = span > 0 ? r.saturated_time_s / span : 0.0;
    out.push_back(r);
  }
  return out;
}

namespace {

/// The times leader_demand samples: n + 1 evenly spaced over [0, t_final].
std::size_t leader_samples(const Scenario& s, std::size_t samples) {
  // The intervals between the run's output times (sim/output_schedule.hpp), in a double:
  // this is asked before a request is refused, whatever its output period.
  const double output_intervals = OutputSchedule::count(s.simulation.output_period_s, s.simulation.t_final_s) - 1;
  const std::size_t n = output_intervals < static_cast<double>(samples) ? static_cast<std::size_t>(output_intervals) : samples;
  return std::max<std::size_t>(1, n);
}

double leader_sample_time(const Scenario& s, std::size_t k, std::size_t n) {
  const double t_final = s.simulation.t_final_s;
  return std::min(t_final, static_cast<double>(k) * (t_final / static_cast<double>(n)));
}

}  // namespace

double leader_wheel_speed(const Scenario& s, const DriveSpec& drive, std::size_t samples) {
  const std::size_t n = leader_samples(s, samples);
  double worst = 0.0;
  for (std::size_t k = 0; k <= n; ++k) {
    const double t = leader_sample_time(s, k, n);
    worst = std::max(worst, requested_wheel_speed(drive, {s.leader.v0(t), s.leader.omega0(t)}));
  }
  return worst;
}

std::optional<LeaderDemand> leader_demand(const Scenario& s, std::size_t samples) {
  if (!s.any_drive()) return std::nullopt;
  const std::size_t n = leader_samples(s, samples);
  std::optional<LeaderDemand> first;
  std::vector<char> exceeded(s.robots.size(), 0);
  for (std::size_t k = 0; k <= n; ++k) {
    const double t = leader_sample_time(s, k, n);
    const Velocity leader{s.leader.v0(t), s.leader.omega0(t)};
    for (std::size_t i = 0; i < s.robots.size(); ++i) {
      const auto& d = s.robots[i].drive;
      if (!d) continue;
      const double w = requested_wheel_speed(*d, leader);
      if (!(w > d->max_wheel_speed_rad_s)) continue;
      exceeded[i] = 1;
      if (!first) first = LeaderDemand{s.robots[i].id, t, leader.v, leader.omega, w, d->max_wheel_speed_rad_s, {}};
    }
  }
  if (!first) return std::nullopt;
  for (std::size_t i = 0; i < s.robots.size(); ++i)
    if (exceeded[i]) first->robots.push_back(s.robots[i].id);
  return first;
}

}  // namespace cotrack
