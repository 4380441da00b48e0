#pragma once
// What a run's network did, for summary.json (`network`, docs/outputs.md) and the block
// `cotrack run` prints when an imperfection is on.
//
//   "network": {
//     "imperfections": ["network.loss", …],       the keys that are on
//     "total": {sent, delivered, lost, samples, latched, mean_age_s, max_age_s},
//     "nodes": [{"node": 0, …}, {"node": 1, …}, …],  0 the leader (its broadcasts)
//     "time_without_spanning_tree_s": …,
//     "intervals_without_spanning_tree": [[from, to], …]
//   }
//
// sent/delivered/lost count messages on edges (one per receiver) and belong to the sender;
// samples, latched and the ages (t_k − send time of what a latch used) to the receiver.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cotrack/sim/closed_loop.hpp"
#include "cotrack/sim/scenario.hpp"

namespace cotrack {

/// The scenario keys of the imperfections that are on, in the order of the format.
std::vector<std::string> imperfection_keys(const Imperfections& imperfections);

nlohmann::ordered_json network_json(const Scenario& scenario, const SimulationReport& report);

/// A few lines for the terminal (empty when no imperfection is on).
std::string network_block(const Scenario& scenario, const SimulationReport& report);

}  // namespace cotrack
