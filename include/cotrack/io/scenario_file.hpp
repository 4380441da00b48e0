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
// phases and drifts given as ranges are drawn when the scenario is loaded, per robot, from
// the seed, by the simulator's rule (sim/clock_draws.hpp, docs/scenario-format.md). With
// graph.schedule.modes the scenario's graph is the union of the modes' edges.
//
// List indices are 0-based positions in the file's lists (robots[0] is the first robot
// written, whatever its id). A key outside the schema, a malformed override, or a bad
// value set by an override is an InputError whose file is "--set" and whose line is 0.

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "cotrack/error.hpp"
#include "cotrack/sim/scenario.hpp"

namespace cotrack {

/// What the loader accepts at most, checked before yaml-cpp builds a tree, so that hostile
/// input (an alias bomb, nesting 10^5 deep, a 10 MB key, a FIFO) is refused in well under a
/// second with bounded memory. docs/reliability.md says why each limit is where it is.
struct ScenarioLimits {
  /// Bytes of a scenario file or text (1 MiB): a 2000-robot scenario with 3 in-edges per
  /// robot is about 300 KB; yaml-cpp reads about 3 MB/s on a single long scalar, so a file
  /// at the limit is parsed twice (count, then load) in about 0.7 s.
  static constexpr std::size_t max_bytes = std::size_t{1} << 20;
  /// Bytes of one --set VALUE (64 KiB, far above any real value; argv allows 128 KiB).
  static constexpr std::size_t max_override_bytes = std::size_t{64} << 10;
  /// Nesting of maps and lists (32): the deepest key of the format,
  /// graph.schedule.modes[].edges[][], is 6 levels below the document's map.
  static constexpr int max_depth = 32;
  /// Values (scalars, maps, lists) in the document, each alias counted as the values it
  /// stands for (200000): a robot with 3 in-edges is about 24 values in 140 bytes, so the
  /// ~7500 robots that 1 MiB holds are about 180000; yaml-cpp spends about 500 bytes per
  /// value, so the tree stays under about 100 MB.
  static constexpr std::size_t max_values = 200000;
};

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

/// The text of a scenario file, read as load_scenario_file reads it: regular files only, at
/// most ScenarioLimits::max_bytes (InputError naming the file otherwise).
std::string read_scenario_file(const std::string& path);

/// The scenario document `yaml` with `overrides` applied, written back as YAML: the text that
/// load_scenario_text reads into the same scenario as load_scenario_text(yaml, source_name,
/// overrides). Validated first (InputError as load_scenario_text). Comments are not kept.
std::string scenario_yaml(std::string_view yaml, const std::string& source_name,
                          const std::vector<std::string>& overrides = {});

/// Every key of the format as a dotted pattern, "[]" standing for any list index
/// ("robots[].pose", "graph.edges[][]"), in the order docs/scenario-format.md lists them.
const std::vector<std::string>& scenario_schema_keys();

}  // namespace cotrack
