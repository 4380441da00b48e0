#pragma once
// The fleet engine's run and the general simulator's of one scenario, reduced to what the
// engine tests compare: the final world poses (leader first) and the traffic.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "cotrack/sim/closed_loop.hpp"
#include "cotrack/sim/fleet_engine.hpp"

namespace cotrack::testing {

struct EngineRun {
  std::vector<Pose> final;  // world poses at t_final, leader first
  NodeTraffic traffic;
};

inline EngineRun engine_run(const Scenario& s, int threads = 1) {
  FleetEngineOptions o;
  o.threads = threads;
  FleetEngine e = FleetEngine::from_scenario(s, o);
  e.run();
  EngineRun r;
  for (int i = 0; i <= e.num_robots(); ++i) r.final.push_back(e.world_pose(i));
  r.traffic = e.traffic();
  return r;
}

struct CoreRun {
  std::vector<Pose> final;
  SimulationReport report;
};

inline CoreRun core_run(const Scenario& s) {
  CoreRun r;
  r.report = simulate(s, [&](const Sample& x) { r.final.assign(x.poses.begin(), x.poses.end()); });
  return r;
}

/// The largest difference of any pose component (x, y, θ) between two lists of poses.
inline double max_deviation(const std::vector<Pose>& a, const std::vector<Pose>& b) {
  EXPECT_EQ(a.size(), b.size());
  double d = 0;
  for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i)
    d = std::max({d, std::abs(a[i].x - b[i].x), std::abs(a[i].y - b[i].y), std::abs(a[i].theta - b[i].theta)});
  return d;
}

}  // namespace cotrack::testing
