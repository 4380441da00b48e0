#pragma once
// `cotrack fleet`: one large run of the sampled-data law (cont-000) on the fleet engine
// (sim/fleet_engine.hpp) — the robots made up around the leader (--robots N, a random:3
// graph unless --graph) or the scenario's own — measured by the run metrics, with the robots
// asked for recorded at every sample t_k = k·T0. The command line writes the records to
// record.csv; the Python module (cotrack.fleet) returns them as arrays. Both call:
//
//   plan_fleet(scenario, request)   every check and the cost (InputError, before anything
//                                   is allocated or written), then the fleet's robots and graph;
//   run_fleet(plan, observer, …)    the run, then summary.json's keys (docs/outputs.md).

#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "cotrack/graph/generators.hpp"
#include "cotrack/sim/fleet_engine.hpp"
#include "cotrack/sim/scenario.hpp"

namespace cotrack {

/// The options of `cotrack fleet`.
struct FleetRequest {
  std::int64_t robots = 0;   ///< --robots N; 0: the scenario's own robots
  std::string graph;         ///< --graph FAMILY[:ARGS] (empty: random:3 with --robots, else the scenario's)
  std::string initial;       ///< --initial random:R (empty: R = 2 with --robots, else the scenario's poses)
  std::uint64_t seed = 1;    ///< --seed
  int threads = 1;           ///< threads over robots
  std::string record;        ///< --record 0,1,2 (0 is the leader)
  bool force = false;        ///< --force
};

/// "0,1,2" → {0, 1, 2}, each in 0..n (0 is the leader); InputError naming --record.
std::vector<int> parse_record(const std::string& text, int n);

/// A checked request and the fleet it makes.
struct FleetPlan {
  const Scenario* scenario = nullptr;
  FleetRequest request;
  std::vector<Pose> shifted;     ///< initial offset-shifted poses, robots 1..n
  std::vector<Offset> offsets;   ///< empty with --robots (zero offsets)
  InAdjacency graph;
  std::vector<int> record;
  std::size_t edges = 0;
  int robots = 0;
  /// Said before the run (empty if nothing): the size of a very large fleet.
  std::string note;
};

/// Every check of `cotrack fleet` (the law, what the engine cannot run exactly, safety and
/// arena, memory, work, record size, the leader's turn, the spanning tree, --record), then the
/// fleet. `scenario` must outlive the plan.
FleetPlan plan_fleet(const Scenario& scenario, const FleetRequest& request);

struct FleetResult {
  nlohmann::ordered_json summary;  ///< summary.json of `cotrack fleet`
  bool diverged = false;
  /// Said after the run (empty if nothing): a turn per interval beyond the quadrature's comfort.
  std::string note;
};

/// Runs the plan; `observer(engine, k)` is called at every sample k (the recorded robots'
/// world poses are engine.world_pose(i)); `progress` (fraction done) may throw to stop.
FleetResult run_fleet(FleetPlan&& plan, const FleetEngine::Observer& observer,
                      const std::function<void(double)>& progress = {});

}  // namespace cotrack
