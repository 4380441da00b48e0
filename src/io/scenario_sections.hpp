#pragma once
// The scenario's sections read from its YAML tree into a validated Scenario. In each map,
// unknown keys are reported before missing ones, missing ones before bad values; sections in
// file order, the graph after the robots it names, the simulation after the controller whose
// period is its default output period, the imperfections (seed, network, sensing, clocks)
// last: the clocks need N, T0 and the seed. Internal to src/io (scenario_file.cpp calls it).

#include <yaml-cpp/yaml.h>

#include <string>

#include "cotrack/sim/scenario.hpp"
#include "yaml_reader.hpp"

namespace cotrack::io_internal {

/// The scenario of the document `root` (a map, overrides applied); `source` becomes
/// Scenario::source. InputError for the first thing wrong, located by `r`.
Scenario read_scenario(const Reader& r, const YAML::Node& root, const std::string& source);

}  // namespace cotrack::io_internal
