#pragma once
// What the differential-drive bases (model/drive.hpp) did over a run, and whether the leader
// asks for more than they can give.
//
// Over a run, robot i with drive (r, L, m) is saturated at an output time t_j when the larger
// wheel speed its law commands, w_i(t_j) = (2|v_i| + |ω_i| L) / (2r) of (D3), exceeds m. The
// command of an output time holds (for the report) until the next one, so
//
//     saturated_time_i = Σ_j [w_i(t_j) > m] · (t_{j+1} − t_j),
//     saturated_fraction_i = saturated_time_i / (t_last − t_first),
//
// a left Riemann sum on the output grid: its resolution is the output period (the run's
// `simulation.output_period`). The largest requested wheel speed is max_j w_i(t_j).
//
// The leader is never saturated. leader_demand() samples (v0(t), ω0(t)) over [0, t_final] and
// reports the first robot whose base cannot follow the leader itself there, w(v0, ω0) > m:
// a formation that tracks such a leader must saturate, whatever the law.

#include <cstddef>
#include <optional>
#include <span>
#include <vector>

#include "cotrack/model/drive.hpp"
#include "cotrack/model/pose.hpp"
#include "cotrack/sim/scenario.hpp"

namespace cotrack {

struct RobotDriveSummary {
  int id = 0;
  double saturated_time_s = 0.0;
  double saturated_fraction = 0.0;
  double max_requested_wheel_speed_rad_s = 0.0;  ///< max over the outputs of (D3)
  double max_requested_at_s = 0.0;
};

class DriveMetrics {
 public:
  /// `drives[i-1]` is robot i's drive (null: none, not reported).
  explicit DriveMetrics(std::vector<const DriveSpec*> drives);
  /// The scenario's drives.
  static DriveMetrics of(const Scenario& s);

  /// One output time: the laws' commands, leader first (Sample::commanded).
  void add(double t, std::span<const Velocity> commanded);
  /// One entry per robot with a drive, in id order.
  std::vector<RobotDriveSummary> summary() const;

 private:
  std::vector<const DriveSpec*> drives_;
  std::vector<RobotDriveSummary> robots_;  // robot i at i − 1
  std::vector<char> saturated_now_;        // at the last output
  std::optional<double> t_first_, t_last_;
};

/// The first time the leader's own (v0, ω0) needs more than a robot's wheels give.
struct LeaderDemand {
  int robot = 0;                  ///< the first robot (lowest id) whose drive it exceeds there
  double t_s = 0.0;               ///< the first sampled time it does
  double v0 = 0.0, omega0 = 0.0;  ///< the leader's command then
  double requested_rad_s = 0.0;   ///< (D3) of (v0, ω0) on that robot's base
  double limit_rad_s = 0.0;       ///< its m
  std::vector<int> robots;        ///< every robot whose drive it exceeds at some sampled time
};

/// (v0, ω0) at `samples` + 1 evenly spaced times over [0, t_final] (and at every output time
/// when there are fewer of those); nothing if no robot has a drive or every drive can follow.
std::optional<LeaderDemand> leader_demand(const Scenario& s, std::size_t samples = 20000);

/// The largest wheel speed (D3) the leader's own (v0, ω0) needs on `drive`, over the same
/// times as leader_demand: what a robot on that base needs just to keep its place.
double leader_wheel_speed(const Scenario& s, const DriveSpec& drive, std::size_t samples = 20000);

}  // namespace cotrack
