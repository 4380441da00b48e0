// The run metrics with a horizon (streamed: nothing held per sample) against the metrics
// computed at the end from the whole history, on real runs of scenarios/paper.yaml.

#include "cotrack/analysis/run_metrics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "cotrack/io/scenario_file.hpp"
#include "cotrack/sim/fleet_engine.hpp"
#include "cotrack/sim/run.hpp"

namespace cotrack {
namespace {

Scenario paper(const std::vector<std::string>& overrides = {}) {
  return load_scenario_file(std::string(COTRACK_SOURCE_DIR) + "/scenarios/paper.yaml", overrides);
}

/// A run's samples, held by the test: (t, shifted poses).
struct Recorded {
  std::vector<double> t;
  std::vector<std::vector<Pose>> shifted;
  RunOutcome outcome;
};

Recorded record(const Scenario& s, RunOptions options) {
  Recorded r;
  const RunStream run = stream_run(s, [&](const Sample& x) {
    r.t.push_back(x.t);
    r.shifted.emplace_back(x.shifted_poses.begin(), x.shifted_poses.end());
  }, options);
  r.outcome = run.outcome;
  return r;
}

RunSummary summarize(const Recorded& r, RunMetricsOptions o, double from_t = -HUGE_VAL) {
  RunMetrics m(o);
  for (std::size_t j = 0; j < r.t.size(); ++j)
    if (r.t[j] >= from_t) m.add(r.t[j], r.shifted[j]);
  return m.summary();
}

void expect_identical(const RunSummary& a, const RunSummary& b) {
  EXPECT_EQ(a.num_samples, b.num_samples);
  EXPECT_EQ(a.t_final_s, b.t_final_s);
  EXPECT_EQ(a.final_max_error, b.final_max_error);
  EXPECT_EQ(a.peak_max_error, b.peak_max_error);
  EXPECT_EQ(a.settling_threshold, b.settling_threshold);
  EXPECT_EQ(a.settling_time_s, b.settling_time_s);
  EXPECT_EQ(a.decay_rate_per_s, b.decay_rate_per_s);
  ASSERT_EQ(a.final_errors.size(), b.final_errors.size());
  for (std::size_t i = 0; i < a.final_errors.size(); ++i) {
    EXPECT_EQ(a.final_errors[i].id, b.final_errors[i].id);
    EXPECT_EQ(a.final_errors[i].norm, b.final_errors[i].norm);
  }
}

/// How often E crosses the threshold (below → not below or back) over the run.
int crossings(const Recorded& r, double threshold) {
  int n = 0;
  bool below = false;
  for (std::size_t j = 0; j < r.t.size(); ++j) {
    const bool now = max_formation_error(r.shifted[j]) < threshold;
    if (j > 0 && now != below) ++n;
    below = now;
  }
  return n;
}

/// The streamed summary (horizon = the planned last output time) equals the history's, bit
/// for bit, and the run did end at the horizon.
void check_streaming_matches_history(const Scenario& s, const RunOptions& options, double threshold) {
  const Recorded r = record(s, options);
  ASSERT_FALSE(r.outcome.diverged);
  const double horizon = last_output_time(s, options.outputs_at_samples);
  ASSERT_EQ(r.t.back(), horizon);
  RunMetricsOptions history{.settle_threshold = threshold};
  RunMetricsOptions streamed{.settle_threshold = threshold, .horizon_s = horizon};
  const RunSummary h = summarize(r, history), st = summarize(r, streamed);
  expect_identical(st, h);
  EXPECT_TRUE(h.decay_rate_per_s.has_value());
}

TEST(RunMetricsStreaming, PaperGeneralEngineIsBitIdenticalToTheHistory) {
  RunOptions o;
  o.engine = Engine::general;
  check_streaming_matches_history(paper(), o, kSettleThreshold);
}

TEST(RunMetricsStreaming, PaperFleetEngineIsBitIdenticalToTheHistory) {
  RunOptions o;
  o.engine = Engine::fleet;
  check_streaming_matches_history(paper(), o, kSettleThreshold);
  o.outputs_at_samples = true;  // the sweep's schedule
  check_streaming_matches_history(paper(), o, kSettleThreshold);
}

TEST(RunMetricsStreaming, AnOutputPeriodThatDoesNotDivideTFinalEndsBeforeIt) {
  // 100 / 0.12 is not an integer: the last output is 833 · 0.12, not t_final.
  const Scenario s = paper({"simulation.output_period=0.12", "simulation.t_final=20"});
  EXPECT_LT(last_output_time(s), s.simulation.t_final_s);
  RunOptions o;
  o.engine = Engine::general;
  check_streaming_matches_history(s, o, kSettleThreshold);
}

TEST(RunMetricsStreaming, TheFleetCommandsHorizonIsTheEnginesLastSampleTime) {
  // run_fleet (use/fleet_run.cpp) gives the metrics t_final: the engine's last sample is there.
  const Scenario s = paper();
  FleetEngine engine = FleetEngine::from_scenario(s, {});
  RunMetrics history, streamed(RunMetricsOptions{.horizon_s = s.simulation.t_final_s});
  engine.run([&](const FleetEngine& e, std::size_t) {
    history.add(e.time(), e.shifted_poses());
    streamed.add(e.time(), e.shifted_poses());
  });
  ASSERT_EQ(history.summary().t_final_s, s.simulation.t_final_s);
  expect_identical(streamed.summary(), history.summary());
  EXPECT_EQ(streamed.held_samples(), 0u);
}

TEST(RunMetricsStreaming, SettlingIsTheLastStretchWhenECrossesTheThresholdManyTimes) {
  // Sensing noise keeps E fluctuating at its floor: a threshold just above the final E is
  // crossed back and forth over the second half.
  const Scenario s = paper({"sensing.noise=0.001", "simulation.t_final=150"});
  for (Engine engine : {Engine::general, Engine::fleet}) {
    RunOptions o;
    o.engine = engine;
    const Recorded r = record(s, o);
    ASSERT_FALSE(r.outcome.diverged);
    const double final_e = max_formation_error(r.shifted.back());
    for (double threshold : {final_e * 1.05, final_e * 0.95}) {
      ASSERT_GE(crossings(r, threshold), 3) << "threshold " << threshold;
      check_streaming_matches_history(s, o, threshold);
      const RunSummary st = summarize(r, {.settle_threshold = threshold, .horizon_s = last_output_time(s)});
      EXPECT_EQ(st.settling_time_s.has_value(), threshold > final_e);
      if (st.settling_time_s) {
        EXPECT_GT(*st.settling_time_s, 0.5 * s.simulation.t_final_s);
      }
    }
  }
}

TEST(RunMetricsStreaming, ARunThatStopsEarlyFitsOverHalfTheHorizonToItsLastSample) {
  // The fleet engine stops after max_steps intervals (a divergence, for the run contract):
  // at t = 75 s of a 100 s horizon.
  const Scenario s = paper();
  RunOptions o;
  o.engine = Engine::fleet;
  o.max_steps = 1875;  // 75 s / 0.04 s
  const Recorded r = record(s, o);
  ASSERT_TRUE(r.outcome.diverged);
  const double horizon = last_output_time(s);
  ASSERT_LT(r.t.back(), horizon);
  ASSERT_GT(r.t.back(), 0.5 * horizon);
  const RunSummary st = summarize(r, {.horizon_s = horizon});
  const RunSummary h = summarize(r, {});
  // Everything but the fit is the history's.
  EXPECT_EQ(st.num_samples, h.num_samples);
  EXPECT_EQ(st.t_final_s, h.t_final_s);
  EXPECT_EQ(st.final_max_error, h.final_max_error);
  EXPECT_EQ(st.peak_max_error, h.peak_max_error);
  EXPECT_EQ(st.settling_time_s, h.settling_time_s);
  // The fit is over [horizon/2, t_last]: the history's fit of the samples from horizon/2 on
  // (whose own window [t_last/2, t_last] holds them all), not over [t_last/2, t_last].
  const RunSummary tail = summarize(r, {}, 0.5 * horizon);
  ASSERT_TRUE(st.decay_rate_per_s && tail.decay_rate_per_s && h.decay_rate_per_s);
  EXPECT_EQ(st.decay_rate_per_s, tail.decay_rate_per_s);
  EXPECT_NE(st.decay_rate_per_s, h.decay_rate_per_s);
}

TEST(RunMetricsStreaming, WithAHorizonNothingIsHeldPerSample) {
  const std::vector<Pose> poses{{0, 0, 0}, {0.1, 0, 0}, {0, 0.2, 0}};
  constexpr std::size_t kSamples = 1000000;
  const double horizon = static_cast<double>(kSamples - 1) * 1e-3;
  RunMetrics streamed(RunMetricsOptions{.horizon_s = horizon});
  RunMetrics history;
  for (std::size_t j = 0; j < kSamples; ++j) {
    const double t = static_cast<double>(j) * 1e-3;
    streamed.add(t, poses);
    if (j < 1000) history.add(t, poses);
  }
  EXPECT_FALSE(streamed.holds_history());
  EXPECT_EQ(streamed.held_samples(), 0u);
  EXPECT_EQ(streamed.summary().num_samples, kSamples);
  EXPECT_THROW(streamed.times(), std::logic_error);
  EXPECT_THROW(streamed.max_errors(), std::logic_error);
  EXPECT_TRUE(history.holds_history());
  EXPECT_GE(history.held_samples(), 2000u);
  EXPECT_EQ(history.times().size(), 1000u);
}

TEST(RunMetricsStreaming, KeepHistoryHoldsTheCurveWithAHorizon) {
  const std::vector<Pose> poses{{0, 0, 0}, {0.1, 0, 0}};
  RunMetrics m(RunMetricsOptions{.horizon_s = 1.0, .keep_history = true});
  m.add(0.0, poses);
  m.add(1.0, poses);
  EXPECT_EQ(m.times(), (std::vector<double>{0.0, 1.0}));
  EXPECT_EQ(m.max_errors().size(), 2u);
}

TEST(RunMetricsStreaming, ASampleAfterTheHorizonIsACallersError) {
  const std::vector<Pose> poses{{0, 0, 0}, {0.1, 0, 0}};
  RunMetrics m(RunMetricsOptions{.horizon_s = 1.0});
  m.add(1.0, poses);
  EXPECT_THROW(m.add(1.0 + 1e-12, poses), std::logic_error);
  EXPECT_THROW(RunMetrics(RunMetricsOptions{.horizon_s = HUGE_VAL}), std::invalid_argument);
}

// A follower whose pose is not a number makes E not a number, whichever robot it is: the
// fleet does not read as close (std::max would have skipped it).
TEST(RunMetricsStreaming, APoseThatIsNotANumberMakesTheErrorNotANumber) {
  const std::vector<Pose> fine{{0, 0, 0}, {1e-4, 0, 0}, {0, 1e-4, 0}};
  for (std::size_t bad = 1; bad <= 2; ++bad) {
    std::vector<Pose> poses = fine;
    poses[bad].x = std::nan("");
    EXPECT_TRUE(std::isnan(max_formation_error(poses))) << bad;
    RunMetrics m({.horizon_s = 2.0});
    m.add(0.0, fine);
    m.add(1.0, fine);
    m.add(2.0, poses);
    const RunSummary sum = m.summary();
    EXPECT_TRUE(std::isnan(sum.final_max_error)) << bad;
    EXPECT_FALSE(sum.settling_time_s.has_value()) << bad;  // below the threshold before, not at the end
  }
}

}  // namespace
}  // namespace cotrack
