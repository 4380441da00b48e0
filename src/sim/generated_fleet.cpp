#include "cotrack/sim/generated_fleet.hpp"

#include <cmath>
#include <numbers>

namespace cotrack {

Pose random_pose_around(const Pose& centre, double radius, SplitMix64& rng) {
  const double r = radius * std::sqrt(rng.uniform()), phi = 2 * std::numbers::pi * rng.uniform();
  return {centre.x + r * std::cos(phi), centre.y + r * std::sin(phi),
          std::numbers::pi - 2 * std::numbers::pi * rng.uniform()};
}

GeneratedFleet generate_fleet(const Pose& leader, int robots, double radius, const GraphFamily& graph,
                              std::uint64_t seed) {
  GeneratedFleet fleet;
  fleet.graph = make_graph(graph, robots, seed);
  fleet.initial.resize(static_cast<std::size_t>(robots));
  SplitMix64 rng(derive_seed(seed, 2));
  for (Pose& q : fleet.initial) q = random_pose_around(leader, radius, rng);
  return fleet;
}

}  // namespace cotrack
