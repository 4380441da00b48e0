#pragma once
// What `cotrack monitor` computes of a running fleet, as a pure function of what it heard
// (no DDS: runtime/monitor_process.hpp feeds it).
//
// Inputs, all times in seconds since the fleet's origin on its clock:
//   - odometry of node r (0: the leader) stamped t: kept in an OdometryTrack per node
//     (runtime/odometry_recorder.hpp: headings unwrapped, read back at any t in its span);
//   - broadcasts of sender j (0: the leader) of sample k, stamped when sent, and when the
//     monitor took them (on the same clock).
//
// At every sampling instant t_k = k·T0 that the odometry of every node covers, in order, it
// computes the formation errors as `cotrack run` writes them to errors.csv (io/run_report.hpp's
// errors_at) and E(t_k) (analysis/run_metrics.hpp's max_formation_error), and checks the rules:
//
//   stale     sender j's newest broadcast stamped at or before t_k is older than
//             runtime.stale_after (3·T0 unless set); never heard counts from t = 0. Fires when
//             it goes stale, once, and again only after j spoke again. value = t_k − the stamp.
//   sampling  two consecutive samples k−1, k of sender j are stamped further apart than
//             T0 ± tolerance (default runtime.gather, T0/10). value = |interval − T0|. Fires
//             at the first bad interval, again only after a good one.
//   error     E(t_k) above the limit (default simulation.divergence_bound). Fires when E
//             rises past it, again only after it came back below.
//   foreign   a writer on a robot's cmd_vel or on a sender's broadcast that is not the
//             robot's (or the leader's) own node (runtime/foreign_writers.hpp, told by the
//             transport: on_foreign). Fires for each such writer, once. value = the foreign
//             writers found on that topic so far, limit 0.
//
// Each firing is one MonitorEvent; counts of every violation (not only the firings) are kept.
// The paper's hypotheses (sampling against the θ- and empirical limits, message age, loss, the
// Lyapunov functions and the claims they certify, pe, saturation, approach, twin) are
// runtime/monitor_rules.hpp's MonitorTheory, fed from here.

#include <cstddef>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cotrack/model/error_coordinates.hpp"
#include "cotrack/runtime/monitor_rules.hpp"
#include "cotrack/runtime/odometry_recorder.hpp"
#include "cotrack/sim/scenario.hpp"

namespace cotrack::runtime {

/// The rules' names, in the order of the report.
inline constexpr const char* kMonitorRules[] = {
    "stale",
    "sampling",
    "age",
    "loss",
    "lyapunov",
    "pe",
    "saturation",
    "approach",
    "twin",
    "error",
    "foreign",
};
/// Whether `name` is one of kMonitorRules.
bool is_monitor_rule(const std::string& name) noexcept;

struct MonitorLimits {
  double period_s = 0.04;          ///< T0
  double stale_after_s = 0.12;     ///< runtime.stale_after
  double sampling_tolerance_s = 0.004;  ///< |interval − T0| allowed
  double error_limit = 1e6;        ///< E allowed

  /// The scenario's: T0, runtime.stale_after, runtime.gather, simulation.divergence_bound.
  static MonitorLimits of(const Scenario& s);
};

struct MonitorEvent {
  double t_s = 0.0;      ///< on the fleet's clock, since the origin
  int robot = 0;         ///< 0: the leader (or the fleet, for `error`: the robot of max e_i)
  std::string rule;
  double value = 0.0;
  double limit = 0.0;
  std::string detail;  ///< foreign: the topic, the writer's GUID and why (empty otherwise)
};

/// Per sender (0: the leader): what its broadcasts said of its sampling.
struct SenderStats {
  int robot = 0;
  std::uint64_t broadcasts = 0;
  std::optional<double> last_stamp_s;
  std::vector<double> offsets_s;    ///< stamp − k·T0 of each broadcast (jitter of the instant)
  std::vector<double> intervals_s;  ///< stamp_k − stamp_{k−1}, consecutive k only
  std::vector<double> latencies_s;  ///< taken − stamp (as the monitor heard it)
  double max_age_s = 0.0;           ///< largest t_k − newest stamp seen at a sample
  std::uint64_t gaps = 0;           ///< samples skipped between consecutive broadcasts
};

/// One sample's errors.
struct MonitorSample {
  double t = 0.0;
  double max_error = 0.0;                 ///< E(t)
  std::vector<FormationError> errors;     ///< robots 1..N
};

class FleetMonitor {
 public:
  FleetMonitor(const Scenario& scenario, const MonitorLimits& limits, const TheoryOptions& theory = {});

  /// The senders on the scenario's edges (ascending, 0 the leader): whose broadcasts count.
  const std::vector<int>& senders() const noexcept { return senders_; }
  const MonitorLimits& limits() const noexcept { return limits_; }

  /// Node r's odometry (0: the leader), wrapped yaw as it travels.
  void on_odometry(int node, double t_s, double x, double y, double wrapped_yaw, const Velocity& u);
  /// A broadcast of `robot` (sample k) stamped stamp_s, taken at taken_s. Not a sender on an
  /// edge, or not newer by k than its last: ignored (false). A `sampling`, `age` or `loss`
  /// event it fires is returned by the next advance(). `age_s`: its age on arrival as the
  /// transport can bound it (rule age; runtime/monitor_rules.hpp); none: taken_s − stamp_s.
  bool on_broadcast(int robot, std::int64_t k, double stamp_s, double taken_s,
                    std::optional<double> age_s = std::nullopt);
  /// A foreign writer found at `t_s` on a topic of `robot` (0: the leader's broadcast); `detail`
  /// names the topic, the writer and why. Returned by the next advance().
  void on_foreign(double t_s, int robot, const std::string& topic, std::string detail);

  /// Robot r's cmd_vel (v, ω), taken at t_s on the fleet's clock (rule saturation).
  void on_command(int robot, double t_s, const Velocity& command);

  /// Evaluates every sampling instant up to `until_s` that the odometry covers and returns the
  /// events fired (also kept: events()). Instants before a node's first odometry are skipped.
  /// `on_sample`, if given, sees each sample evaluated, in order (the live bridge publishes it).
  std::vector<MonitorEvent> advance(double until_s, const std::function<void(const MonitorSample&)>& on_sample = {});

  std::size_t samples() const noexcept { return samples_; }
  std::size_t skipped() const noexcept { return skipped_; }
  const std::optional<MonitorSample>& last() const noexcept { return last_; }
  /// The next sample index to evaluate.
  std::int64_t next_k() const noexcept { return next_k_; }
  const std::vector<MonitorEvent>& events() const noexcept { return events_; }
  /// Violations of a rule (every sample or interval that broke it, fired or not).
  std::uint64_t violations(const std::string& rule) const;
  const std::vector<SenderStats>& sender_stats() const noexcept { return stats_; }
  const std::vector<OdometryTrack>& tracks() const noexcept { return tracks_; }
  double peak_error() const noexcept { return peak_error_; }
  MonitorTheory& theory() noexcept { return *theory_; }
  const MonitorTheory& theory() const noexcept { return *theory_; }

 private:
  struct SenderState {
    std::optional<std::int64_t> last_k;
    std::optional<double> last_stamp;
    std::deque<double> pending;  ///< stamps not yet passed by a sample, in k order
    std::optional<double> newest_at_sample;  ///< newest stamp ≤ the last sample's t_k
    bool stale = false;
    bool sampling_bad = false;
  };
  std::size_t sender_index(int robot) const;
  void fire(std::vector<MonitorEvent>& out, MonitorEvent e);

  const Scenario& scenario_;
  MonitorLimits limits_;
  std::vector<int> senders_;
  std::vector<SenderState> state_;
  std::vector<SenderStats> stats_;
  std::vector<OdometryTrack> tracks_;
  std::int64_t next_k_ = 0;
  std::size_t samples_ = 0, skipped_ = 0;
  std::optional<MonitorSample> last_;
  bool error_high_ = false;
  double peak_error_ = 0.0;
  std::uint64_t stale_violations_ = 0, sampling_violations_ = 0, error_violations_ = 0, foreign_violations_ = 0;
  std::map<std::string, std::uint64_t> foreign_by_topic_;
  std::vector<MonitorEvent> events_;
  std::vector<MonitorEvent> pending_;  ///< fired by on_broadcast, handed out by advance
  std::unique_ptr<MonitorTheory> theory_;
};

}  // namespace cotrack::runtime
