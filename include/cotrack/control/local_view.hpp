#pragma once
// What one robot knows when it computes its command: the distributed contract.
//
// Robot i sees its own offset-shifted pose (Remark 1), the offset-shifted poses its
// in-neighbours j sent it with the weights a_ij (j = 0 is the leader, whose pose is
// unshifted), the leader broadcast (t, v0(t), ω0(t)) and its own gains. It never sees
// the fleet, so a simulator and a network runtime call the very same law.

#include <span>

#include "cotrack/model/pose.hpp"

namespace cotrack {

/// A pose received from in-neighbour j with weight a_ij.
struct NeighbourPose {
  double weight = 0.0;  ///< a_ij > 0
  Pose pose;            ///< offset-shifted pose of j (the leader's own pose for j = 0)
};

/// The leader's broadcast: time and its reference velocities at that time.
struct LeaderBroadcast {
  double t = 0.0;
  double v0 = 0.0;
  double omega0 = 0.0;
};

/// Positive gains k_v, k_ω of (cont-00) / (cont-000).
struct Gains {
  double kv = 1.0;
  double komega = 0.5;
};

struct LocalView {
  Pose self;                                ///< robot i's offset-shifted pose
  std::span<const NeighbourPose> neighbours;  ///< in-neighbours of i, with a_ij
  LeaderBroadcast leader;
  Gains gains;
};

}  // namespace cotrack
