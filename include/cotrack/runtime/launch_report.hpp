#pragma once
// summary.json's "launch" object of `cotrack launch`: how the launch ran (clock, rates,
// outputs, deviation from `cotrack run`), what its nodes reported (runtime/node_report.hpp:
// messages summed, latencies and jitter as the worst node's), the leader's report as it wrote
// it, the odometry heard and the faults. Keys and their order are the file's format.
//
// A node quantile with no value (an empty sample: null in its report) is left out of the
// worst-node figures, never read as a number.

#include <cstddef>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "cotrack/runtime/launch_plan.hpp"
#include "cotrack/runtime/node_report.hpp"

namespace cotrack::runtime {

/// What the nodes' reports add up to: counts summed over the nodes (missed_at_latch is the sum
/// of their `missed`), quantiles the worst node's.
struct NodeTotals {
  std::uint64_t received = 0, dropped = 0, missed_at_latch = 0, samples = 0;
  /// runtime/foreign_writers.hpp and runtime/plausibility.hpp, summed over the nodes.
  std::uint64_t foreign_writers = 0, refused_foreign = 0, refused_implausible = 0;
  double odom_to_cmd_vel_p50_s = 0.0, odom_to_cmd_vel_p99_s = 0.0;  ///< the worst node's (0: none)
  double sample_jitter_p99_s = 0.0, latch_lag_p99_s = 0.0;
  int nodes_under_sched_fifo = 0;
  std::size_t control_threads = 0;  ///< the most any node process ran
  int nodes_with_sched_slice = 0;
};

NodeTotals node_totals(const std::vector<NodeReport>& nodes);

struct OdometryHeardSummary {
  std::size_t node = 0;  ///< 0: the leader
  std::size_t messages = 0;
  std::optional<double> first_t_s, last_t_s;
};

struct LaunchReport {
  std::string clock;
  double command_rate_hz = 0.0;
  std::optional<double> odom_lead_s;
  double duration_s = 0.0;
  std::string ended;  ///< "duration reached", "clock stopped", "interrupted"
  std::size_t outputs = 0;
  double deviation_from_simulation_m = 0.0;
  std::string reference;
  int rt_priority = 0;
  int nodes_per_process = 1;  ///< robots per node process, as chosen (runtime/launch_plan.hpp)
  std::string layout = "given";  ///< "auto" when the launch chose it
  double sched_slice_s = 0.0;
  std::optional<int> cpu_latency_us;  ///< the PM QoS request held while the fleet ran (none: null)
  nlohmann::ordered_json leader;  ///< the leader's report as it wrote it (null: none)
  std::vector<OdometryHeardSummary> odometry_heard;
  struct Fault {
    PlannedFault planned;
    bool done = false;
  };
  std::vector<Fault> faults;
  struct Command {
    PlannedCommand planned;
    std::optional<double> ran_at_s;  ///< the fleet's clock when it ran (none: never reached)
    int status = -1;                 ///< its exit status (−1: did not exit by itself)
  };
  std::vector<Command> commands;  ///< --exec-at
  std::vector<NodeReport> nodes;  ///< in robot order, the robots whose report was read
  /// The plant's report (`cotrack plant --report`) as it wrote it (null: none); its foreign
  /// writers on cmd_vel count in messages.foreign_writers.
  nlohmann::ordered_json plant;
};

/// The clock a launch's latencies are measured on, from LaunchReport::clock: "sim" for a
/// launch on the sim clock ("sim (lockstep)", "sim (paced)", "sim"), else "system".
std::string latencies_clock(const std::string& clock);

nlohmann::ordered_json to_json(const LaunchReport& report);

}  // namespace cotrack::runtime
