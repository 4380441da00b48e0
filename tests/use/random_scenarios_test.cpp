// A seeded property test over random scenarios (tests/support/random_scenario.hpp: 1-4
// robots, horizons of 1-12 s, every law, periods from 0.01 s to 3 s, divergence bounds from 5
// to 1e6), in process, calling what each command calls (io/requests.hpp's checks, then
// stream_run, analyze_scenario, Sweep, compare_one). For every scenario and command:
// - the outcome is one of those the command documents: done, diverged, or bad input (an
//   InputError, as exit status 2) — never another exception (the CLI's internal error);
// - it ends within its budget: the thread's CPU time stays under kCommandBudgetS (below), and
//   analyze's empirical search under its own --empirical-budget plus kCommandBudgetS;
// - the divergence rule holds (sim/divergence.hpp): a run that did not diverge reaches its
//   last output time with E ≤ simulation.divergence_bound at every output; one that diverged
//   kept only outputs within the bound, before diverged_at_s; the same run with the bound out
//   of reach follows the same outputs bit for bit and, on the fleet engine (which checks at
//   the outputs' sampling instants), shows E above the bound exactly at diverged_at_s;
// - a scenario without a spanning tree from the leader is bad input, and only those are
//   refused by the loader;
// - the sweep's and compare's rows agree with the run: diverged ⇔ the sweep's final error
//   is NaN, settled ⇔ below the threshold, compare's row of the scenario's own law is the run.
//
// COTRACK_PROPERTY_SCENARIOS sets how many (default 300, seeds 1..n).

#include <gtest/gtest.h>
#include <time.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "cotrack/analysis/convergence.hpp"
#include "cotrack/analysis/run_metrics.hpp"
#include "cotrack/analysis/scenario_analysis.hpp"
#include "cotrack/error.hpp"
#include "cotrack/use/requests.hpp"
#include "cotrack/io/scenario_file.hpp"
#include "cotrack/sim/divergence.hpp"
#include "cotrack/sim/run.hpp"
#include "cotrack/study/compare.hpp"
#include "cotrack/study/sweep.hpp"
#include "support/random_scenario.hpp"

namespace cotrack {
namespace {

// CPU seconds any one command may take here: a run's own budget is its step budget (10⁶ +
// 1000 per sampling interval or output, io/requests.cpp; docs/reliability.md), which a
// diverging 4-robot run on the general simulator, spinning faster at every step, can use up
// at a few µs a step.
constexpr double kCommandBudgetS = 10.0;
constexpr double kEmpiricalBudgetS = 0.05;  // analyze --empirical-budget

double thread_cpu_s() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

int scenario_count() {
  const char* env = std::getenv("COTRACK_PROPERTY_SCENARIOS");
  return env ? std::atoi(env) : 300;
}

enum class Outcome { done, diverged, bad_input };

std::string current_seed;

/// The most CPU any command took, and which (printed at the end).
struct Slowest {
  double cpu_s = 0.0;
  std::string what;
};
Slowest slowest;
std::map<std::string, double> cpu_by_command;

/// Runs `f`, classifying what it ends with; anything but an InputError escaping is a failure.
Outcome classify(const std::string& what, const std::function<Outcome()>& f, double budget_s = kCommandBudgetS) {
  const double start = thread_cpu_s();
  Outcome out = Outcome::bad_input;
  try {
    out = f();
  } catch (const InputError&) {
    out = Outcome::bad_input;
  } catch (const std::exception& e) {
    ADD_FAILURE() << what << ": an internal error: " << e.what();
  }
  const double cpu = thread_cpu_s() - start;
  cpu_by_command[what] += cpu;
  if (cpu > slowest.cpu_s) slowest = {cpu, what + " of " + current_seed};
  EXPECT_LE(cpu, budget_s) << what << " took " << cpu << " s of CPU";
  return out;
}

struct Observed {
  std::vector<double> t, e;
  std::vector<std::vector<Pose>> poses;
};

Observed observe(const Scenario& s, RunStream& result, const RunOptions& options) {
  Observed o;
  const DivergenceRule rule{s.simulation.divergence_bound};
  result = stream_run(s, [&](const Sample& x) {
    o.t.push_back(x.t);
    o.e.push_back(max_formation_error(x.shifted_poses));
    o.poses.emplace_back(x.poses.begin(), x.poses.end());
    EXPECT_EQ(rule.first_breaking(x.shifted_poses).has_value(), !(o.e.back() <= rule.bound)) << "at t = " << x.t;
  }, options);
  return o;
}

TEST(RandomScenarios, EveryCommandEndsWithinItsBudgetAndTheDivergenceRuleHolds) {
  const int n = scenario_count();
  int loaded = 0, diverged = 0, converged = 0, refused = 0, analyzed = 0;
  for (int seed = 1; seed <= n; ++seed) {
    const test::RandomScenario r = test::random_scenario(static_cast<std::uint64_t>(seed));
    SCOPED_TRACE("seed " + std::to_string(seed) + ":\n" + r.yaml);
    current_seed = "seed " + std::to_string(seed);
    const std::string source = "random-" + std::to_string(seed) + ".yaml";
    auto load = [&](const std::vector<std::string>& overrides) { return load_scenario_text(r.yaml, source, overrides); };

    // ---- the loader: refuses exactly the scenarios without a spanning tree.
    std::optional<Scenario> s;
    classify("load", [&] {
      s = load({});
      return Outcome::done;
    });
    EXPECT_EQ(s.has_value(), r.spanning_tree);
    if (!s) continue;
    ++loaded;

    // ---- run: the divergence rule, and the same run with the bound out of reach.
    RunStream run;
    Observed out;
    const Outcome ran = classify("run", [&] {
      const RunBackstops backstops = check_run_request(*s, false, false);
      RunOptions options;
      options.max_steps = backstops.max_steps;
      out = observe(*s, run, options);
      return run.outcome.diverged ? Outcome::diverged : Outcome::done;
    });
    if (ran == Outcome::bad_input) {
      ++refused;
      continue;
    }
    if (out.t.empty()) {  // only a run that breaks the rule at t = 0, before its first output
      EXPECT_EQ(ran, Outcome::diverged);
      EXPECT_EQ(run.outcome.diverged_at_s, 0.0);
      std::vector<Pose> shifted = {s->leader.initial_pose()};
      for (const RobotSpec& robot : s->robots)
        shifted.push_back({robot.initial_pose.x - robot.offset.px, robot.initial_pose.y - robot.offset.py,
                           robot.initial_pose.theta});
      EXPECT_GT(max_formation_error(shifted), s->simulation.divergence_bound);
      ++diverged;
      continue;
    }
    const double bound = s->simulation.divergence_bound;
    for (std::size_t j = 0; j < out.t.size(); ++j) EXPECT_LE(out.e[j], bound) << "kept E(" << out.t[j] << ")";
    const double last = last_output_time(*s);
    if (ran == Outcome::done) {
      EXPECT_EQ(out.t.back(), last);
      ++converged;
    } else {
      ++diverged;
      EXPECT_TRUE(std::isfinite(run.outcome.diverged_at_s));
      EXPECT_GT(run.outcome.diverged_at_s, out.t.back());
      EXPECT_LE(run.outcome.diverged_at_s, last);
      EXPECT_FALSE(run.outcome.message.empty());
      if (run.outcome.message.find("step budget") == std::string::npos) {
        // The rule stopped it: the same run without a reachable bound goes on past diverged_at_s.
        // (Up to one output period past diverged_at_s: the outputs before are the same times,
        // and an unbounded diverging run would spin on to its step budget.)
        Scenario free = *s;
        free.simulation.divergence_bound = 1e300;
        free.simulation.t_final_s =
            std::min(s->simulation.t_final_s, run.outcome.diverged_at_s + 1.5 * s->simulation.output_period_s);
        RunStream again;
        Observed o;
        classify("run, bound out of reach", [&] {
          RunOptions options;
          options.max_steps = check_run_request(free, false, false).max_steps;
          o = observe(free, again, options);
          return Outcome::done;
        });
        ASSERT_GE(o.t.size(), out.t.size());
        for (std::size_t j = 0; j < out.t.size(); ++j) {
          EXPECT_EQ(o.t[j], out.t[j]);
          EXPECT_EQ(o.e[j], out.e[j]) << "t = " << out.t[j];  // the bound does not change the trajectory
        }
        if (run.engine.engine == Engine::fleet && o.t.size() > out.t.size()) {
          EXPECT_EQ(o.t[out.t.size()], run.outcome.diverged_at_s);
          EXPECT_FALSE(o.e[out.t.size()] <= bound) << "E = " << o.e[out.t.size()];
        }
      }
    }

    // ---- analyze: within its budget; its limits bracket its own trials.
    classify(
        "analyze",
        [&] {
          check_analyze_request(*s, false);
          analysis::AnalyzeOptions options;
          options.empirical.budget_cpu_s = kEmpiricalBudgetS;
          const analysis::ScenarioAnalysis a = analysis::analyze_scenario(*s, options);
          ++analyzed;
          EXPECT_TRUE(a.assumptions.spanning_tree);
          EXPECT_TRUE(a.theta_limit.has_value());
          if (a.empirical) {
            EXPECT_LE(a.empirical->cpu_s, kEmpiricalBudgetS + kCommandBudgetS);
            if (a.empirical->found) {  // the bracket is two of its trials: one converged, one not
              EXPECT_LT(a.empirical->limit_s, a.empirical->failing_s);
              bool at_limit = false, at_failing = false;
              for (const analysis::PeriodTrial& t : a.empirical->trials) {
                at_limit |= t.period_s == a.empirical->limit_s && t.converged;
                at_failing |= t.period_s == a.empirical->failing_s && !t.converged;
              }
              EXPECT_TRUE(at_limit);
              EXPECT_TRUE(at_failing);
            } else {
              EXPECT_FALSE(a.empirical->reason.empty());
            }
            for (const analysis::PeriodTrial& t : a.empirical->trials) {
              EXPECT_EQ(t.converged, !t.diverged && t.final_error < convergence_threshold(*s));
              if (t.diverged) {
                EXPECT_EQ(t.max_error, HUGE_VAL);
              }
            }
          }
          return Outcome::done;
        },
        kEmpiricalBudgetS + kCommandBudgetS);

    // ---- sweep over kv (every law has it): diverged ⇔ NaN, settled ⇔ below the threshold.
    if (seed % 3 == 0) {
      classify("sweep", [&] {
        SweepSpec spec;
        spec.load = load;
        spec.params = {parse_sweep_param("controller.kv=0.5:2:3")};
        const Sweep sweep(spec);
        for (const SweepRunResult& x : sweep.results()) {
          EXPECT_EQ(x.diverged, std::isnan(x.final_error));
          EXPECT_EQ(x.threshold, convergence_threshold(*s));
          EXPECT_EQ(x.settling_time.has_value(), !x.diverged && x.final_error < x.threshold);
        }
        return Outcome::done;
      });
    }

    // ---- compare, the scenario's own law: the run's row.
    if (seed % 3 == 1) {
      CompareSpec spec;
      spec.load = load;
      spec.laws = {r.law};
      std::optional<CompareRun> x;
      classify("compare", [&] {
        x = compare_one(spec, r.law, 0);
        return x->diverged ? Outcome::diverged : Outcome::done;
      });
      if (x) {
        EXPECT_EQ(x->diverged, ran == Outcome::diverged);
        if (!x->diverged && ran == Outcome::done) {
          EXPECT_EQ(x->final_error, out.e.back());
          EXPECT_EQ(x->t, out.t);
        }
        EXPECT_EQ(x->settling_time_s.has_value(), !x->diverged && x->final_error < convergence_threshold(*s));
      }
    }
  }
  // The generator reaches every outcome (else the properties above were never exercised).
  EXPECT_GT(loaded, n / 2);
  EXPECT_GT(converged, n / 10);
  EXPECT_GT(diverged, n / 20);
  EXPECT_GT(analyzed, n / 4);
  RecordProperty("loaded", loaded);
  RecordProperty("diverged", diverged);
  RecordProperty("converged", converged);
  RecordProperty("refused", refused);
  std::printf("%d scenarios: %d loaded, %d converged or finished, %d diverged, %d refused by run, %d analyzed\n", n,
              loaded, converged, diverged, refused, analyzed);
  std::printf("the slowest command: %s, %.3g s of CPU; CPU by command:", slowest.what.c_str(), slowest.cpu_s);
  for (const auto& [what, cpu] : cpu_by_command) std::printf(" %s %.3g s;", what.c_str(), cpu);
  std::printf("\n");
}

}  // namespace
}  // namespace cotrack
