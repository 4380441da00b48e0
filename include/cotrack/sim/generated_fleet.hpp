#pragma once
// A large fleet made up around a scenario's leader, for runs of thousands to millions of
// robots (`cotrack fleet`, the benchmarks), where listing every robot in a file is no way
// to work.
//
// Robot i = 1..N starts uniformly in the disc of radius R around the leader's initial
// position (radius R·√u, angle 2πu'), with a heading uniform in (−π, π], and a zero
// formation offset: the formation is a rendezvous on the leader. The graph comes from a
// family of graph/generators.hpp (random:K by default, seeded, with a spanning tree from
// the leader). Everything is a function of the seed: the graph of make_graph(family, N,
// seed), the poses from SplitMix64(derive_seed(seed, 2)).

#include <cstdint>
#include <vector>

#include "cotrack/graph/generators.hpp"
#include "cotrack/model/pose.hpp"
#include "cotrack/random/splitmix.hpp"

namespace cotrack {

struct GeneratedFleet {
  std::vector<Pose> initial;  ///< robots 1..N (index i − 1); offsets are zero, so these are also the shifted poses
  InAdjacency graph;
};

/// A pose drawn around `centre`: position uniform in the disc of radius R about its (x, y)
/// (radius R·√u, angle 2πu'), heading uniform in (−π, π] (the centre's heading is not used).
/// Three draws of `rng`, in that order. `cotrack sweep --initial random:R` and
/// `cotrack fleet` draw their initial states with it too.
Pose random_pose_around(const Pose& centre, double radius, SplitMix64& rng);

GeneratedFleet generate_fleet(const Pose& leader_initial, int robots, double radius, const GraphFamily& graph,
                              std::uint64_t seed);

}  // namespace cotrack
