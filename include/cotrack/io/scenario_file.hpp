#pragma once
// Loads a scenario from YAML (the format of docs/scenario-format.md) and validates it.
//
// Everything a user can get wrong — YAML syntax, unknown or missing keys, wrong types,
// values out of range, a graph without a spanning tree from the leader, expressions
// that do not parse — is reported as one InputError naming the file, the 1-based line
// and the dotted key (e.g. "controller.period", "robots[2].pose", "graph.edges[4]").
// No exception of yaml-cpp or muparser leaves these functions.
//
// Overrides are "dotted.key=VALUE" strings (from `cotrack run --set`). They are applied
// to the YAML tree before validation; VALUE is parsed as YAML, so numbers, expressions,
// lists and maps all work:
//
//     controller.law=continuous   controller.period=0.1   leader.omega=0.8+0.4*sin(t)
//     robots[0].pose=[0,0,0]      graph.edges[2]=[1,3,0.5]   analysis.pe_window=6.3
//     seed=3   network.loss=0.3   sensing.noise=1e-3   clocks.phase.uniform[1]=0.02
//
// The imperfection keys (seed, network, sensing, clocks, graph.schedule) fill
// Scenario::imperfections and Scenario::seed; absent, they are Imperfections{} and 0. Clock
// phases and drifts given as ranges are drawn here, per robot, from the seed (the stream is
// documented in docs/scenario-format.md and sim/imperfections.hpp). With graph.schedule.modes
// the scenario's graph is the union of the modes' edges.
//
// List indices are 0-based positions in the file's lists (robots[0] is the first robot
// written, whatever its id). A key outside the schema, a malformed override, or a bad
// value set by an override is an InputError whose file is "--set" and whose line is 0.

#include <string>
#include <string_view>
#include <vector>

#include "cotrack/error.hpp"
#include "cotrack/sim/scenario.hpp"

namespace cotrack {

struct LoadOptions {
  /// Reject a graph without a directed spanning tree rooted at the leader (Assumption 3).
  /// `cotrack analyze` turns this off to *report* the failed assumption instead.
  bool require_spanning_tree = true;
};

/// Loads and validates a scenario. `overrides` are "dotted.key=VALUE" strings from
/// `cotrack run --set` applied to the YAML tree before validation (VALUE is parsed as YAML,
/// so `--set controller.law=continuous`, `--set controller.period=0.1`,
/// `--set leader.omega="0.8+0.4*sin(t)"`, `--set robots[0].pose=[0,0,0]` all work;
/// an override of a key that does not exist in the schema is an InputError with file "--set").
Scenario load_scenario_file(const std::string& path, const std::vector<std::string>& overrides = {},
                            const LoadOptions& options = {});

/// Same, from text; `source_name` is used as the file in error messages.
Scenario load_scenario_text(std::string_view yaml, const std::string& source_name,
                            const std::vector<std::string>& overrides = {},
                            const LoadOptions& options = {});

/// Every key of the format as a dotted pattern, "[]" standing for any list index
/// ("robots[].pose", "graph.edges[][]"), in the order docs/scenario-format.md lists them.
const std::vector<std::string>& scenario_schema_keys();

}  // namespace cotrack
