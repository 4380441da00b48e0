#pragma once
// Every output of a simulated run kept in memory (sim/closed_loop.hpp's simulate): times,
// poses, shifted poses, applied and commanded inputs, one vector per output time.

#include <vector>

#include "cotrack/sim/closed_loop.hpp"

namespace cotrack::testing {

struct SimRecord {
  std::vector<double> t;
  std::vector<std::vector<Pose>> poses, shifted;
  std::vector<std::vector<Velocity>> inputs;     ///< applied (after any drive's saturation)
  std::vector<std::vector<Velocity>> commanded;  ///< what the law asked for
};

inline SimRecord record_simulation(const Scenario& s) {
  SimRecord r;
  simulate(s, [&](const Sample& x) {
    r.t.push_back(x.t);
    r.poses.emplace_back(x.poses.begin(), x.poses.end());
    r.shifted.emplace_back(x.shifted_poses.begin(), x.shifted_poses.end());
    r.inputs.emplace_back(x.inputs.begin(), x.inputs.end());
    r.commanded.emplace_back(x.commanded.begin(), x.commanded.end());
  });
  return r;
}

}  // namespace cotrack::testing
