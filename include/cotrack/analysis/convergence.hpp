#pragma once
// The convergence threshold of a scenario: the max formation error E below which a run
// counts as converged, in E's units (metres and radians, docs/outputs.md).
//
// `analysis.threshold` is either a number (absolute) or `{relative: f}`: f times the
// formation's size, the largest distance between two robots' offsets p_i0 (the leader
// excluded), taken as 1 where fewer than two offsets differ (a formation without a shape has
// no size to scale by). Default: 1e-3 absolute, as cotrack has always used.
//
// One threshold serves every report: the settling time of `cotrack run` and `fleet`
// (summary.json's settling_threshold), "converged" in sweeps and compare, and the criterion
// of analyze's empirical sampling limit.

#include <span>

#include "cotrack/analysis/run_metrics.hpp"
#include "cotrack/model/pose.hpp"
#include "cotrack/sim/scenario.hpp"

namespace cotrack {

/// The largest distance between two of the offsets; 1 when fewer than two differ.
double formation_size(std::span<const Offset> offsets);
/// The same of a scenario's robots.
double formation_size(const Scenario& scenario);

/// `analysis.threshold` in E's units, for a fleet with these offsets.
double convergence_threshold(const ThresholdSpec& spec, std::span<const Offset> offsets);
/// The same for the scenario's own robots.
double convergence_threshold(const Scenario& scenario);

}  // namespace cotrack
