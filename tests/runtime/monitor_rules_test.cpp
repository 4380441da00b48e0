// The paper's hypotheses as `cotrack monitor` checks them (runtime/monitor_rules.hpp, fed by
// FleetMonitor) on constructed inputs: the Lyapunov functions equal the library's on the same
// poses, and each rule — sampling against the θ- and empirical limits, loss, pe, saturation,
// approach, twin — fires where it is broken and stays quiet on clean input.

#include "cotrack/runtime/monitor_rules.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "cotrack/analysis/lyapunov_monitor.hpp"
#include "cotrack/error.hpp"
#include "cotrack/model/drive.hpp"
#include "cotrack/runtime/fleet_monitor.hpp"
#include "cotrack/sim/run.hpp"
#include "support/paper_scenario.hpp"

namespace cotrack::runtime {
namespace {

namespace fs = std::filesystem;

/// The paper's scenario over 20 s (the PE window 2π/ω̄ fits in it) and its library run with
/// outputs at every t_k.
struct PaperRun {
  Scenario s;
  RunRecord rec;
  PaperRun() : s(testing::paper_scenario(Law::sampled)) {
    s.simulation.t_final_s = 20.0;
    RunOptions o;
    o.outputs_at_samples = true;
    rec = simulate_run(s, o);
  }
  const Pose& pose(std::size_t j, int r) const {
    return rec.poses[j * static_cast<std::size_t>(rec.nodes) + static_cast<std::size_t>(r)];
  }
  const Velocity& input(std::size_t j, int r) const {
    return rec.inputs[j * static_cast<std::size_t>(rec.nodes) + static_cast<std::size_t>(r)];
  }
  /// Feeds output j (its odometry, every sender's broadcast) to `m`; robot `moved` displaced by
  /// dx (−1: none), the leader's ω replaced by `leader_omega` when given.
  void feed(FleetMonitor& m, std::size_t j, int moved = -1, double dx = 0.0,
            std::optional<double> leader_omega = std::nullopt) const {
    const double t = rec.t[j];
    for (int r = 0; r < rec.nodes; ++r) {
      const Pose& p = pose(j, r);
      Velocity u = input(j, r);
      if (r == 0 && leader_omega) u.omega = *leader_omega;
      m.on_odometry(r, t, p.x + (r == moved ? dx : 0.0), p.y, p.theta, u);
    }
    const auto k = static_cast<std::int64_t>(std::llround(t / s.controller.period_s));
    for (const int sender : m.senders()) m.on_broadcast(sender, k, t, t);
  }
  /// Every output at a sampling instant (t_K = t_final is one here: 20 / 0.04 = 500).
  std::size_t outputs() const { return rec.t.size(); }
};

std::size_t count_rule(const std::vector<MonitorEvent>& ev, const std::string& rule) {
  std::size_t n = 0;
  for (const auto& e : ev) n += e.rule == rule;
  return n;
}

TEST(MonitorRules, TheRuleListNamesEveryRuleOnce) {
  for (const char* r : {"stale", "sampling", "loss", "pe", "saturation", "approach", "twin", "error"})
    EXPECT_TRUE(is_monitor_rule(r)) << r;
  EXPECT_FALSE(is_monitor_rule("lyapunov"));
}

TEST(MonitorRules, TheLibrarysRunRaisesNoAlarmAndItsLyapunovFunctionsAreTheLibrarys) {
  const PaperRun run;
  ASSERT_FALSE(run.rec.outcome.diverged);
  FleetMonitor m(run.s, MonitorLimits::of(run.s));
  for (std::size_t j = 0; j < run.outputs(); ++j) run.feed(m, j);
  const std::vector<MonitorEvent> ev = m.advance(run.rec.t.back());
  EXPECT_TRUE(ev.empty()) << ev.front().rule << " at " << ev.front().t_s << ": " << ev.front().value << " > "
                          << ev.front().limit;
  ASSERT_EQ(m.samples(), run.outputs());
  for (const char* r : kMonitorRules) EXPECT_EQ(m.violations(r), 0u) << r;
  // The twin is the same run: it compared every sample and found E equal to rounding.
  const nlohmann::ordered_json th = m.theory().summary_json();
  EXPECT_EQ(th["twin"]["samples_compared"].get<std::size_t>(), run.outputs()) << th.dump();
  EXPECT_LT(th["twin"]["max_difference"].get<double>(), 1e-9) << th.dump();
  EXPECT_GT(th["twin"]["limit"].get<double>(), 0.01) << th.dump();  // data one sample old: tens of cm
  // pe checked from t = ⌈T/T0⌉·T0 on, never below μ.
  ASSERT_TRUE(th["pe"]["checked"].get<bool>()) << th.dump();
  EXPECT_GE(th["pe"]["min_integral"].get<double>(), th["pe"]["mu"].get<double>()) << th.dump();

  // The Lyapunov functions: analysis::LyapunovMonitor as `cotrack run --lyapunov` builds it,
  // on the same poses.
  analysis::AnalyzeOptions ao;
  ao.empirical_limit = false;
  const analysis::ScenarioAnalysis a = analysis::analyze_scenario(run.s, ao);
  ASSERT_TRUE(a.constants);
  analysis::LyapunovMonitor lib(run.s, a);
  const auto& rows = m.theory().lyapunov();
  ASSERT_EQ(rows.size(), run.outputs());
  std::vector<Pose> world(static_cast<std::size_t>(run.rec.nodes)), shifted(world.size());
  std::vector<Velocity> u(world.size());
  for (std::size_t j = 0; j < run.outputs(); ++j) {
    for (int r = 0; r < run.rec.nodes; ++r) {
      world[static_cast<std::size_t>(r)] = run.pose(j, r);
      u[static_cast<std::size_t>(r)] = run.input(j, r);
      shifted[static_cast<std::size_t>(r)] =
          r == 0 ? run.pose(j, r) : shift_by_offset(run.pose(j, r), run.s.robots[static_cast<std::size_t>(r - 1)].offset);
    }
    const analysis::LyapunovRow want = lib.add(Sample{run.rec.t[j], world, shifted, u, u});
    const analysis::LyapunovRow& got = rows[j];
    EXPECT_NEAR(got.t, want.t, 1e-12);
    EXPECT_NEAR(got.V0, want.V0, 1e-12 * std::max(1.0, std::abs(want.V0))) << j;
    EXPECT_NEAR(got.V1, want.V1, 1e-12 * std::max(1.0, std::abs(want.V1))) << j;
    EXPECT_NEAR(got.W1, want.W1, 1e-12 * std::max(1.0, std::abs(want.W1))) << j;
    EXPECT_NEAR(got.W3, want.W3, 1e-12 * std::max(1.0, std::abs(want.W3))) << j;
    EXPECT_NEAR(got.Omega, want.Omega, 1e-12 * std::max(1.0, std::abs(want.Omega))) << j;
    EXPECT_NEAR(got.norm, want.norm, 1e-12 * std::max(1.0, want.norm)) << j;
  }
  EXPECT_GT(rows.front().V0, 0.0);  // the paper's initial headings differ: not trivially zero
}

TEST(MonitorRules, TwinFiresWhenTheObservedErrorLeavesThePredictionByMoreThanItsLimit) {
  const PaperRun run;
  TheoryOptions o;
  o.twin_limit = 0.05;
  FleetMonitor m(run.s, MonitorLimits::of(run.s), o);
  // Robot 2 displaced by 100 m from t = 10 s on: its ‖e_2‖ ≥ 100 − E, so |ΔE| ≥ 100 − 2E > 0.05
  // at every sample from there (E < 49 on this run), and 0 before.
  for (std::size_t j = 0; j < run.outputs(); ++j) run.feed(m, j, run.rec.t[j] >= 10.0 - 1e-9 ? 2 : -1, 100.0);
  const std::vector<MonitorEvent> ev = m.advance(run.rec.t.back());
  ASSERT_EQ(count_rule(ev, "twin"), 1u);
  for (const auto& e : ev)
    if (e.rule == "twin") {
      EXPECT_NEAR(e.t_s, 10.0, 1e-9);
      EXPECT_GT(e.value, 0.05);
      EXPECT_DOUBLE_EQ(e.limit, 0.05);
    }
}

TEST(MonitorRules, PeFiresWhenTheLeaderStopsTurningForAWindow) {
  const PaperRun run;
  FleetMonitor m(run.s, MonitorLimits::of(run.s), TheoryOptions{.twin = false});
  // ω0 reported 0 from t = 10 s on: the window's integral falls below μ within one window.
  for (std::size_t j = 0; j < run.outputs(); ++j)
    run.feed(m, j, -1, 0.0, run.rec.t[j] >= 10.0 - 1e-9 ? std::optional<double>(0.0) : std::nullopt);
  const std::vector<MonitorEvent> ev = m.advance(run.rec.t.back());
  ASSERT_EQ(count_rule(ev, "pe"), 1u);
  const nlohmann::ordered_json th = m.theory().summary_json();
  const double T = th["pe"]["T_s"].get<double>(), mu = th["pe"]["mu"].get<double>();
  for (const auto& e : ev)
    if (e.rule == "pe") {
      EXPECT_GT(e.t_s, 10.0);
      EXPECT_LE(e.t_s, 10.0 + T + 0.04);
      EXPECT_LT(e.value, mu);
      EXPECT_DOUBLE_EQ(e.limit, mu);
    }
}

TEST(MonitorRules, SamplingFiresAtAnIntervalBeyondTheEmpiricalLimitAndTheThetaLimitWithout) {
  const Scenario s = testing::paper_scenario(Law::sampled);
  for (const std::optional<double> empirical : {std::optional<double>(0.5), std::optional<double>()}) {
    FleetMonitor m(s, MonitorLimits::of(s), TheoryOptions{.empirical_limit_s = empirical, .twin = false});
    const double limit = *m.theory().sampling_limit_s();
    if (empirical) EXPECT_DOUBLE_EQ(limit, 0.5);
    else EXPECT_NEAR(limit, 1.8408087530171213, 1e-9);  // cotrack analyze's theta_limit
    // Robot 1's samples k = 0, 1 stamped 0 and 0.04 (quiet), k = 2 at 0.04 + 1.01·limit.
    m.on_broadcast(1, 0, 0.0, 0.0);
    m.on_broadcast(1, 1, 0.04, 0.04);
    std::vector<MonitorEvent> ev = m.advance(-1.0);  // only what the broadcasts fired
    EXPECT_EQ(count_rule(ev, "sampling"), 0u);
    m.on_broadcast(1, 2, 0.04 + 1.01 * limit, 0.04 + 1.01 * limit);
    ev = m.advance(-1.0);
    // Both sampling checks broke: |interval − T0| > tolerance, and the interval > the limit.
    ASSERT_EQ(count_rule(ev, "sampling"), 2u);
    EXPECT_NEAR(ev.back().value, 1.01 * limit, 1e-9);
    EXPECT_DOUBLE_EQ(ev.back().limit, limit);
  }
}

TEST(MonitorRules, LossFiresWhenAWindowMissesMoreThanTheBreakingPointAndNotWithout) {
  const Scenario s = testing::paper_scenario(Law::sampled);
  for (const bool with_limit : {true, false}) {
    FleetMonitor m(s, MonitorLimits::of(s),
                   TheoryOptions{.loss_breaking_point = with_limit ? std::optional<double>(0.08) : std::nullopt,
                                 .twin = false});
    // Robot 2: every index to 199, then every second one missing (50 % loss) to 399.
    std::vector<MonitorEvent> ev;
    for (std::int64_t k = 0; k < 400; ++k)
      if (k < 200 || k % 2 == 0) {
        m.on_broadcast(2, k, 0.04 * static_cast<double>(k), 0.04 * static_cast<double>(k));
        const auto e = m.advance(-1.0);
        ev.insert(ev.end(), e.begin(), e.end());
        if (k < 200) EXPECT_EQ(count_rule(e, "loss"), 0u) << k;
      }
    const nlohmann::ordered_json th = m.theory().summary_json();
    const auto& st = th["sampling_limits"]["senders"][2];
    EXPECT_EQ(st["robot"].get<int>(), 2);
    EXPECT_EQ(st["sample_indices_missing"].get<int>(), 99);  // 201, 203, …, 397
    EXPECT_NEAR(st["max_window_loss"].get<double>(), 0.5, 0.01);
    if (!with_limit) {
      EXPECT_EQ(count_rule(ev, "loss"), 0u);
      continue;
    }
    ASSERT_EQ(count_rule(ev, "loss"), 1u);
    // The window's loss passes 0.08 at the 9th missing index within the last 100: k = 218.
    for (const auto& e : ev)
      if (e.rule == "loss") {
        EXPECT_DOUBLE_EQ(e.t_s, 0.04 * 218);
        EXPECT_NEAR(e.value, 0.09, 1e-12);
        EXPECT_DOUBLE_EQ(e.limit, 0.08);
      }
  }
}

TEST(MonitorRules, SaturationFiresOnACommandNeedingAWheelBeyondItsLimit) {
  Scenario s = testing::paper_scenario(Law::sampled);
  const DriveSpec d{.wheel_radius_m = 0.033, .axle_length_m = 0.16, .max_wheel_speed_rad_s = 6.67};
  s.robots[0].drive = d;
  FleetMonitor m(s, MonitorLimits::of(s), TheoryOptions{.twin = false});
  m.on_command(1, 0.0, {0.1, 0.0});  // 0.1/0.033 = 3.03 rad/s: inside
  m.on_command(2, 0.0, {5.0, 0.0});  // robot 2 has no drive: not checked
  EXPECT_TRUE(m.advance(-1.0).empty());
  m.on_command(1, 0.04, {0.2, 1.0});  // (2·0.2 + 0.16)/(2·0.033) = 8.48 rad/s
  m.on_command(1, 0.08, {0.25, 0.0});  // still beyond: no second event
  std::vector<MonitorEvent> ev = m.advance(-1.0);
  ASSERT_EQ(ev.size(), 1u);
  EXPECT_EQ(ev[0].rule, "saturation");
  EXPECT_EQ(ev[0].robot, 1);
  EXPECT_DOUBLE_EQ(ev[0].t_s, 0.04);
  EXPECT_DOUBLE_EQ(ev[0].value, requested_wheel_speed(d, {0.2, 1.0}));
  EXPECT_DOUBLE_EQ(ev[0].limit, 6.67);
  EXPECT_EQ(m.violations("saturation"), 2u);
}

TEST(MonitorRules, ApproachFiresOncePerCloseApproachAndNotForAFormationApart) {
  Scenario s = testing::paper_scenario(Law::sampled);
  s.bodies.safety_radius_m = 0.2;  // discs of 0.2 m: the formation's 1 m offsets keep them apart
  // The leader on the x axis at 4 m/s, each robot at its offset (E = 0), robot 1 (offset
  // (−1, 0)) moved by `dx` in x: at dx = 1.9 it is 0.1 m from robot 3 (offset (1, 0)).
  auto feed = [&](FleetMonitor& m, std::int64_t k, double dx) {
    const double t = 0.04 * static_cast<double>(k);
    m.on_odometry(0, t, 4 * t, 0.0, 0.0, {4.0, testing::paper_omega0(t)});
    for (const RobotSpec& r : s.robots)
      m.on_odometry(r.id, t, 4 * t + r.offset.px + (r.id == 1 ? dx : 0.0), r.offset.py, 0.0, {4.0, 0.0});
  };
  FleetMonitor quiet(s, MonitorLimits::of(s), TheoryOptions{.twin = false});
  for (std::int64_t k = 0; k <= 100; ++k) feed(quiet, k, 0.0);
  EXPECT_EQ(count_rule(quiet.advance(4.0), "approach"), 0u);
  EXPECT_EQ(quiet.violations("approach"), 0u);

  FleetMonitor close(s, MonitorLimits::of(s), TheoryOptions{.twin = false});
  // Moved from k = 40 to 59, twice: at k = 40..59 and 80..89 (two approaches, two events).
  for (std::int64_t k = 0; k <= 100; ++k) feed(close, k, (k >= 40 && k < 60) || (k >= 80 && k < 90) ? 1.9 : 0.0);
  const std::vector<MonitorEvent> ev = close.advance(4.0);
  ASSERT_EQ(count_rule(ev, "approach"), 2u) << close.theory().summary_json().dump();
  for (const auto& e : ev)
    if (e.rule == "approach") {
      EXPECT_EQ(e.robot, 1);
      EXPECT_NEAR(e.value, 0.1, 1e-9);
      EXPECT_DOUBLE_EQ(e.limit, 0.4);
      // BodyMetrics moves the robots on straight segments between samples: the approach
      // starts within the interval before the first moved sample.
      EXPECT_TRUE(std::abs(e.t_s - 1.6) < 1e-9 || std::abs(e.t_s - 3.2) < 1e-9) << e.t_s;
    }
}

TEST(MonitorRules, TheBreakingPointOfARobustnessCsvIsItsFirstValueWithMedianAboveATenthOfAMetre) {
  const fs::path dir = fs::temp_directory_path() / ("cotrack-monitor-rules-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  {
    std::ofstream f(dir / "loss.csv");
    f << "run,seed,network.loss,final_error,settling_time,decay_rate,diverged\n"
         "0,1,0,0.01,1,1,0\n1,2,0,0.02,1,1,0\n2,3,0.05,0.05,1,1,0\n3,4,0.05,0.2,1,1,0\n4,5,0.05,0.06,1,1,0\n"
         "5,6,0.1,0.2,1,1,0\n6,7,0.1,0.3,1,1,0\n";
    std::ofstream g(dir / "bad.csv");
    g << "run,seed,network.loss,final_error\n0,1,zero,0.1\n";
  }
  TheoryOptions o;
  read_breaking_point((dir / "loss.csv").string(), o);
  ASSERT_TRUE(o.loss_breaking_point);
  EXPECT_DOUBLE_EQ(*o.loss_breaking_point, 0.1);  // 0.05's median is 0.06
  try {
    read_breaking_point((dir / "bad.csv").string(), o);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().line, 2);
    EXPECT_EQ(e.where().key, "network.loss");
  }
  // The study in the repository: Bernoulli loss breaks at p = 0.08 (docs/robustness.md).
  TheoryOptions paper;
  read_breaking_point(COTRACK_SOURCE_DIR "/docs/robustness/loss-fine.csv", paper);
  ASSERT_TRUE(paper.loss_breaking_point);
  EXPECT_NEAR(*paper.loss_breaking_point, 0.08, 1e-12);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace cotrack::runtime
