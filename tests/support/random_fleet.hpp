#pragma once
// A fleet of n robots around the paper's leader on the graph random:3, with random offsets
// in [−2, 2]² and headings in (−π, π), each robot within half a metre of its place: the
// engines' tests at sizes the paper's four robots do not reach.

#include <cstdint>

#include "cotrack/graph/generators.hpp"
#include "cotrack/random/splitmix.hpp"
#include "support/paper_scenario.hpp"

namespace cotrack::testing {

inline Scenario random_fleet(int n, std::uint64_t seed, double t_final) {
  Scenario s = paper_scenario(Law::sampled);
  s.robots.clear();
  SplitMix64 rng(seed);
  for (int i = 1; i <= n; ++i) {
    const Offset off{4 * rng.uniform() - 2, 4 * rng.uniform() - 2};
    s.robots.push_back({i, {off.px + rng.uniform() - 0.5, -6.25 + off.py + rng.uniform() - 0.5,
                            (2 * rng.uniform() - 1) * 3.14159}, off});
  }
  s.graph = random_graph(n, 3, seed).to_digraph();
  s.simulation.t_final_s = t_final;
  return s;
}

}  // namespace cotrack::testing
