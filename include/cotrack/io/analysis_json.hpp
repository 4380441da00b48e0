#pragma once
// JSON of `cotrack analyze --json` and of the Lyapunov checks in summary.json.
// Keys follow the paper's symbols; see docs/analysis.md.

#include <nlohmann/json.hpp>

#include "cotrack/analysis/lyapunov_monitor.hpp"
#include "cotrack/analysis/scenario_analysis.hpp"

namespace cotrack {

nlohmann::ordered_json analysis_json(const Scenario& scenario, const analysis::ScenarioAnalysis& a);
nlohmann::ordered_json lyapunov_checks_json(const analysis::LyapunovChecks& c);

}  // namespace cotrack
