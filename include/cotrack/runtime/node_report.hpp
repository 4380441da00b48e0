#pragma once
// What `cotrack node --report FILE` writes at exit, one robot's counts and timings, and what
// `cotrack launch` reads back: one type, one JSON writer and one reader, shared by both.
//
// The JSON keys and their order are the file's format (docs/runtime.md); a quantile of an
// empty sample has no value — std::nullopt here, `null` in the file, and a `null` read back
// (or a NaN written by a quantile that returns NaN for an empty sample) is no value again,
// never an error.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <utility>
#include <vector>

#include "cotrack/runtime/node_core.hpp"
#include "cotrack/runtime/node_process.hpp"

namespace cotrack::runtime {

struct NodeReport {
  int robot = 0;
  std::uint64_t samples = 0;
  std::uint64_t gathered_all = 0;
  std::uint64_t missed = 0;
  std::vector<std::pair<int, std::uint64_t>> missed_by_neighbour;  ///< (j, count), 0: the leader
  std::uint64_t received = 0;
  std::uint64_t dropped = 0;
  std::uint64_t ignored = 0;
  /// Broadcasts refused as implausible (runtime/plausibility.hpp): index ahead, position jump.
  std::uint64_t refused_ahead = 0, refused_jump = 0;
  /// Writers found foreign on the broadcasts it reads, and their samples dropped
  /// (runtime.accept_foreign: false; runtime/foreign_writers.hpp).
  std::uint64_t foreign_writers = 0, refused_foreign = 0;
  std::uint64_t commands = 0;
  std::uint64_t safe_stops = 0;
  std::uint64_t own_pose_advanced = 0;
  bool sample_0_sent_ahead = false;
  double first_latch_wait_s = -1.0;
  std::optional<double> latch_lag_p50_s, latch_lag_p99_s;
  std::optional<double> sample_jitter_p50_s, sample_jitter_p99_s;
  std::optional<double> odom_to_cmd_vel_p50_s, odom_to_cmd_vel_p99_s;
  /// Broadcasts that came after their sample's latch (NodeStats::late_written_s): how many, and
  /// how long after t_k their senders wrote them (median, largest).
  std::uint64_t late_arrivals = 0;
  std::optional<double> late_written_p50_s, late_written_max_s;
  std::uint64_t gathers_extended = 0;  ///< gathers given back a late wake-up (NodeOptions::late_wake_s)
  double stamp_offset_mean_s = 0.0;
  std::uint64_t ready_sent = 0;
  std::uint64_t holds_expired = 0;
  bool realtime = false;
  std::size_t control_threads = 1;
  double sched_slice_s = 0.0;
  std::uint64_t pose_wrong_frame = 0;     ///< pose messages refused for their frame_id
  std::uint64_t pose_without_origin = 0;  ///< odometry unused for want of an odometry origin
  std::vector<NodeEvent> events;
  double cpu_s = 0.0;  ///< this robot's share of its process's CPU time
  std::size_t robots_in_process = 1;
  double process_cpu_s = 0.0;
};

/// Robot r's report in a process that hosted `hosted` robots and used `process_cpu_s` of CPU.
NodeReport node_report_of(const NodeProcessReport& r, std::size_t hosted, double process_cpu_s);

nlohmann::ordered_json to_json(const NodeReport& report);
/// The inverse of to_json. A key absent or null is its default (no value for a quantile);
/// InputError naming `source` and the key for a value of the wrong type.
NodeReport node_report_from_json(const nlohmann::ordered_json& j, const std::string& source = "node report");
/// The report in `path`, or nothing if the file is absent or is not JSON (a node that was
/// killed writes none).
std::optional<NodeReport> read_node_report(const std::filesystem::path& path);

}  // namespace cotrack::runtime
