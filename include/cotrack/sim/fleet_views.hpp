#pragma once
// The communication step of a simulated fleet: who hears whom.
//
// For every robot i, a buffer holds the broadcasts its in-neighbours j sent it (CSR order
// of the graph, j = 0 the leader) with the weights a_ij. communicate() fills the buffers
// from the fleet's world poses — the only place where the fleet is seen as a whole —:
// each node computes its broadcast (θ, x̃) of its offset-shifted pose (x − p^x, y − p^y, θ)
// of Remark 1 once, and every receiver gets a copy. view(i) hands robot i its LocalView,
// which is all its law may read.

#include <span>
#include <vector>

#include "cotrack/control/local_view.hpp"
#include "cotrack/graph/digraph.hpp"
#include "cotrack/model/pose.hpp"

namespace cotrack {

class FleetViews {
 public:
  /// offsets[i-1] is robot i's formation offset p_i0; empty means all zero.
  FleetViews(const Digraph& graph, Gains gains, std::vector<Offset> offsets = {});

  /// Delivers each node's shifted pose, given world poses (index 0 leader, 1..N followers).
  void communicate(std::span<const Pose> world_poses);
  /// Same, from world poses stacked as [x0 y0 θ0 x1 y1 θ1 …].
  void communicate_stacked(std::span<const double> state);

  /// Robot i's view (i = 1..N): `self` is its own broadcast of the last communicate().
  LocalView view(int i, const LeaderBroadcast& leader) const;

 private:
  void deliver();  // copies every sent broadcast into its receivers' buffers

  Gains gains_;
  std::vector<Offset> offsets_;      // index 0 (leader) is zero
  std::vector<std::size_t> start_;   // row starts, size N+1
  std::vector<std::size_t> from_;    // sender of each received broadcast
  std::vector<ReceivedBroadcast> received_;
  std::vector<RobotBroadcast> sent_;  // what each node broadcast, index 0..N
};

}  // namespace cotrack
