#pragma once
// The run contract's records (sim/run.hpp): what either engine gives its observer at each
// output time (Sample) and what it reports of the network over a run (NodeTraffic,
// SimulationReport). They sit here, below both engines, so that the fleet engine
// (sim/fleet_engine.hpp) and the general simulator (sim/closed_loop.hpp) share them without
// either including the other.

#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "cotrack/model/pose.hpp"

namespace cotrack {

/// What an engine reports at each output time (RunObserver). Index 0 is the leader, 1..N followers.
struct Sample {
  double t = 0.0;
  std::span<const Pose> poses;          ///< world-frame poses (offsets added back)
  std::span<const Pose> shifted_poses;  ///< offset-shifted poses (leader unshifted)
  std::span<const Velocity> inputs;     ///< (v, ω) applied from t on (leader: v0(t), ω0(t))
  /// (v, ω) the laws command from t on: `inputs` before a robot's drive saturates them
  /// (model/drive.hpp); the same numbers for a robot without a drive.
  std::span<const Velocity> commanded;
};

/// The network traffic of one node over a run.
struct NodeTraffic {
  std::uint64_t sent = 0;       ///< messages put on its out-edges (one per receiver)
  std::uint64_t delivered = 0;  ///< of those, delivered (some may arrive after t_final)
  std::uint64_t lost = 0;       ///< of those, lost by the channel
  std::uint64_t samples = 0;    ///< latches (robots; the leader: broadcasts)
  std::uint64_t latched = 0;    ///< messages its latches used (robots)
  std::uint64_t broadcasts = 0; ///< samples at which it broadcast (robots; all of them unless triggered)
  std::uint64_t suppressed = 0; ///< samples the trigger (control/trigger.hpp, (T1)) kept silent
  double mean_age_s = 0.0;      ///< mean age t_k − sent of what it latched
  double max_age_s = 0.0;
};

/// What a run's network did; nodes[0] is the leader, nodes[i] robot i.
struct SimulationReport {
  std::vector<NodeTraffic> nodes;
  NodeTraffic total;                       ///< sums, and the age over every latched message
  double time_without_spanning_tree_s = 0.0;
  std::vector<std::pair<double, double>> intervals_without_spanning_tree;
};

}  // namespace cotrack
