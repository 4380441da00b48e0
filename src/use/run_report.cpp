#include "cotrack/use/run_report.hpp"

#include <fmt/format.h>

#include "cotrack/analysis/convergence.hpp"
#include "cotrack/io/analysis_json.hpp"
#include "cotrack/io/body_report.hpp"
#include "cotrack/io/network_report.hpp"

namespace cotrack {

std::string fleet_turn_note(double max_turn_rad) {
  if (!(max_turn_rad > 0.5)) return {};
  return fmt::format(
      "a robot turned by {:.2g} rad against the leader within one sampling interval; above about 0.5 rad the "
      "fleet engine's quadrature is no longer at rounding level (about 1e-9 at 1.5 rad). --engine general "
      "integrates at the scenario's tolerances.",
      max_turn_rad);
}

namespace {
analysis::AnalyzeOptions no_empirical() {
  analysis::AnalyzeOptions o;
  o.empirical_limit = false;
  return o;
}
}  // namespace

RunReport::RunReport(const Scenario& s, bool lyapunov)
    : scenario_(s),
      lyapunov_(lyapunov),
      metrics_(RunMetricsOptions{.settle_threshold = convergence_threshold(s), .horizon_s = last_output_time(s)}),
      drive_(DriveMetrics::of(s)),
      bodies_(s.bodies, s.num_robots()),
      demand_(leader_demand(s)) {
  if (!lyapunov) return;
  analysis_ = analysis::analyze_scenario(s, no_empirical());
  if (!analysis_.constants) {
    for (const std::string& u : analysis_.unavailable) reason_ += (reason_.empty() ? "" : "; ") + u;
    return;
  }
  monitor_.emplace(s, analysis_);
}

std::optional<analysis::LyapunovRow> RunReport::add(const Sample& s) {
  metrics_.add(s.t, s.shifted_poses);
  if (scenario_.any_drive()) drive_.add(s.t, s.commanded);
  if (scenario_.bodies.any()) bodies_.add(s.t, s.poses);
  if (monitor_) return monitor_->add(s);
  return std::nullopt;
}

nlohmann::ordered_json RunReport::summary(const RunStream& run) const {
  nlohmann::ordered_json summary =
      summary_json(scenario_, metrics_.summary(),
                   {.engine = "simulator", .num_robots = scenario_.num_robots(), .diverged = run.outcome.diverged,
                    .diverged_at_s = run.outcome.diverged_at_s, .diverged_reason = run.outcome.message,
                    .per_robot = true});
  if (lyapunov_) {
    if (!monitor_) {
      summary["lyapunov"] = {{"available", false}, {"reason", reason_}};
      summary["violations"] = 0;
    } else {
      nlohmann::ordered_json j = lyapunov_checks_json(monitor_->checks());
      j["available"] = true;
      summary["lyapunov"] = j;
      summary["violations"] = monitor_->checks().violations();
    }
  }
  summary["network"] = network_json(scenario_, run.network);
  if (run.engine.engine == Engine::fleet) {
    // `engine` names the schema of a `cotrack run` summary; which engine computed it is said
    // here, only when it was the fleet engine (a general run's file is as it always was).
    summary["run_engine"] = "fleet";
    summary["max_turn_per_interval"] = run.fleet_max_turn_rad;
  }
  if (scenario_.any_drive()) summary["drive"] = drive_json(scenario_, drive_.summary(), demand_);
  if (scenario_.bodies.any()) summary["bodies"] = bodies_json(bodies_.summary());
  return summary;
}

}  // namespace cotrack
