#include "cotrack/study/compare.hpp"

#include "cotrack/sim/run.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "cotrack/analysis/convergence.hpp"
#include "cotrack/analysis/quantile.hpp"
#include "cotrack/analysis/run_metrics.hpp"
#include "cotrack/control/robot_controller.hpp"
#include "cotrack/error.hpp"
#include "cotrack/leader/expression.hpp"
#include "cotrack/random/splitmix.hpp"
#include "cotrack/sim/closed_loop.hpp"
#include "cotrack/sim/generated_fleet.hpp"

namespace cotrack {

const std::vector<std::string>& compare_law_names() {
  static const std::vector<std::string> names = {"sampled", "continuous", "kanayama", "naive-hold"};
  return names;
}

std::vector<std::string> parse_compare_laws(const std::string& text) {
  const SourceLocation at{"--laws", 0, "--laws"};
  const std::vector<std::string>& known = compare_law_names();
  std::vector<std::string> out;
  std::string cur;
  auto take = [&] {
    if (cur.empty()) throw InputError(at, "an empty law in \"" + text + "\"; expected a comma-separated list of sampled, continuous, kanayama, naive-hold");
    if (std::find(known.begin(), known.end(), cur) == known.end())
      throw InputError(at, "unknown law \"" + cur + "\"; expected a comma-separated list of sampled, continuous, "
                           "kanayama, naive-hold");
    if (std::find(out.begin(), out.end(), cur) != out.end())
      throw InputError(at, "law \"" + cur + "\" is listed twice");
    out.push_back(cur);
    cur.clear();
  };
  for (char c : text) {
    if (c == ',') take();
    else cur += c;
  }
  take();
  return out;
}

Scenario compare_scenario(const CompareSpec& spec, const std::string& law, std::size_t run) {
  Scenario s = spec.load({"controller.law=" + law});
  if (!compare_draws(spec)) return s;
  // The draws of `cotrack sweep`'s run r (study/sweep.cpp): the same states for every law.
  const std::uint64_t seed_r = derive_seed(spec.seed, run);
  SplitMix64 rng(seed_r);
  for (RobotSpec& r : s.robots)
    r.initial_pose = spec.initial_radius ? random_pose_around(r.initial_pose, *spec.initial_radius, rng)
                                         : r.initial_pose;
  s.seed = derive_seed(seed_r, 2);
  return s;
}

CompareRun compare_one(const CompareSpec& spec, const std::string& law, std::size_t run,
                       const std::function<void(double)>& progress) {
  const Scenario s = compare_scenario(spec, law, run);
  CompareRun out;
  out.law = law;
  out.run = run;
  out.seed = compare_draws(spec) ? derive_seed(spec.seed, run) : 0;
  // The curves E(t) are the figures' (out.t, out.error): held, by request.
  const RunMetricsOptions keep{.settle_threshold = convergence_threshold(s), .horizon_s = last_output_time(s),
                               .keep_history = true};
  RunMetrics metrics(keep), wrapped(keep);
  std::vector<Pose> turned;
  const auto n = static_cast<double>(s.num_robots());
  double last_t = 0.0, last_power = 0.0, last_excess = 0.0;
  bool first = true;
  RunOptions options;  // the engine `cotrack run` takes (sim/run.hpp), so a row is that run
  options.progress = progress;
  auto add = [&](const Sample& x) {
    metrics.add(x.t, x.shifted_poses);
    turned.assign(x.shifted_poses.begin(), x.shifted_poses.end());
    for (std::size_t i = 1; i < turned.size(); ++i)
      turned[i].theta = turned[0].theta + std::remainder(turned[i].theta - turned[0].theta, 2 * std::numbers::pi);
    wrapped.add(x.t, turned);
    // (C1): the command applied from the previous output on, times the step to this one.
    if (!first) {
      out.effort += last_power * (x.t - last_t);
      out.excess_effort += last_excess * (x.t - last_t);
    }
    first = false;
    last_t = x.t;
    last_power = last_excess = 0.0;
    const Velocity& u0 = x.inputs[0];
    for (std::size_t i = 1; i < x.inputs.size(); ++i) {
      const Velocity& u = x.inputs[i];
      last_power += u.v * u.v + u.omega * u.omega;
      last_excess += (u.v - u0.v) * (u.v - u0.v) + (u.omega - u0.omega) * (u.omega - u0.omega);
    }
    last_power /= n;
    last_excess /= n;
  };
  const RunStream result = stream_run(s, add, options);
  const SimulationReport& report = result.network;
  out.diverged = result.outcome.diverged;
  const RunSummary sum = metrics.summary();
  out.final_error = sum.final_max_error;
  out.settling_time_s = out.diverged ? std::nullopt : sum.settling_time_s;
  out.peak_error = sum.peak_max_error;
  const RunSummary sum2 = wrapped.summary();
  out.final_error_mod2pi = sum2.final_max_error;
  out.settling_time_mod2pi_s = out.diverged ? std::nullopt : sum2.settling_time_s;
  out.peak_error_mod2pi = sum2.peak_max_error;
  out.t = metrics.times();
  out.error = metrics.max_errors();
  out.error_mod2pi = wrapped.max_errors();
  const double t_end = out.t.empty() ? 0.0 : out.t.back();
  if (HoldPolicy(s.controller.law).continuous()) {
    out.messages_per_robot_s = out.leader_messages_per_robot_s = HUGE_VAL;  // (C2)
  } else if (!report.nodes.empty() && t_end > 0) {
    out.messages_per_robot_s = static_cast<double>(report.total.sent) / (n * t_end);
    out.leader_messages_per_robot_s = static_cast<double>(report.nodes[0].sent) / (n * t_end);
  }
  return out;
}

bool leader_is_constant(const Scenario& scenario) {
  auto constant = [](const Expression& e) {
    try {  // a constant expression has no variable: evaluate_constant refuses one that uses t
      evaluate_constant(e.text(), e.where());
      return true;
    } catch (const InputError&) {
      return false;
    }
  };
  return constant(scenario.leader.v0_expression()) && constant(scenario.leader.omega0_expression());
}

std::vector<std::string> compare_notes(const Scenario& scenario, const std::vector<std::string>& laws,
                                       const std::vector<std::vector<CompareRun>>& by_law) {
  std::vector<std::string> notes;
  const double threshold = convergence_threshold(scenario);
  const bool many = !by_law.empty() && by_law[0].size() > 1;
  for (std::size_t l = 0; l < laws.size() && l < by_law.size(); ++l) {
    std::vector<double> on_r, wrapped;
    for (const CompareRun& x : by_law[l]) on_r.push_back(x.final_error), wrapped.push_back(x.final_error_mod2pi);
    const double r = quantile(on_r, 0.5), w = quantile(wrapped, 0.5);
    if (!(std::abs(r - w) > threshold)) continue;
    const double turns = r / (2 * std::numbers::pi);
    notes.push_back(fmt::format(
        "{}: {}final error {:.4g} with headings on R (the paper's E, compare.csv final_error) against {:.3g} "
        "mod 2π{}", laws[l], many ? "median " : "", r, w,
        std::abs(turns - std::round(turns)) < 0.01 && std::round(turns) >= 1
            ? fmt::format(": {:.0f} whole turn{} (2π each) from θ0, in formation in the plane", std::round(turns),
                          std::round(turns) == 1 ? "" : "s")
            : std::string()));
  }
  const bool both = std::find(laws.begin(), laws.end(), "sampled") != laws.end() &&
                    std::find(laws.begin(), laws.end(), "naive-hold") != laws.end();
  if (both && leader_is_constant(scenario))
    notes.push_back(fmt::format(
        "naive-hold and sampled coincide here: the leader's v0 = {} and ω0 = {} are constant, so holding them at "
        "t_k (the naive hold) changes nothing", scenario.leader.v0_expression().text(),
        scenario.leader.omega0_expression().text()));
  return notes;
}

}  // namespace cotrack
