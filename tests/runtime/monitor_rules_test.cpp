// The paper's hypotheses as `cotrack monitor` checks them (runtime/monitor_rules.hpp, fed by
// FleetMonitor) on constructed inputs: the Lyapunov functions equal the library's on the same
// poses, and each rule — sampling against the θ- and empirical limits, loss, pe, saturation,
// approach, twin — fires where it is broken and stays quiet on clean input.

#include "cotrack/runtime/monitor_rules.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>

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
  /// `tweak` changes the scenario before the run (a period, a network).
  explicit PaperRun(const std::function<void(Scenario&)>& tweak = {}) : s(testing::paper_scenario(Law::sampled)) {
    s.simulation.t_final_s = 20.0;
    if (tweak) tweak(s);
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
  /// dx and turned by dtheta (−1: none), the leader's ω replaced by `leader_omega` when given.
  void feed(FleetMonitor& m, std::size_t j, int moved = -1, double dx = 0.0,
            std::optional<double> leader_omega = std::nullopt, double dtheta = 0.0) const {
    const double t = rec.t[j];
    for (int r = 0; r < rec.nodes; ++r) {
      const Pose& p = pose(j, r);
      Velocity u = input(j, r);
      if (r == 0 && leader_omega) u.omega = *leader_omega;
      m.on_odometry(r, t, p.x + (r == moved ? dx : 0.0), p.y, p.theta + (r == moved ? dtheta : 0.0), u);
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
  const std::vector<std::string> names{"stale", "sampling", "age",  "loss",  "lyapunov", "pe",
                                       "saturation", "approach", "twin", "error", "foreign"};
  for (const std::string& r : names) EXPECT_TRUE(is_monitor_rule(r)) << r;
  EXPECT_EQ(std::size(kMonitorRules), names.size());
  EXPECT_FALSE(is_monitor_rule("delay"));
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

// Robot 2's broadcasts k = 0..199 stamped k·T0 and taken 1 ms later, except k = 100..109
// (taken 50 ms late) and k = 150 (80 ms): ages on arrival known to the bit of their sums.
TEST(MonitorRules, AgeFiresAtABroadcastOlderOnArrivalThanTheDelayBreakingPointAndIsReportedWithoutOne) {
  const Scenario s = testing::paper_scenario(Law::sampled);
  auto age_of = [](std::int64_t k) { return k == 150 ? 0.08 : k >= 100 && k < 110 ? 0.05 : 0.001; };
  for (const bool with_limit : {true, false}) {
    TheoryOptions o;
    o.twin = false;
    if (with_limit) o.delay_breaking_point_s = 0.02;  // delay-fine.csv's: the first grid point
    FleetMonitor m(s, MonitorLimits::of(s), o);
    std::vector<MonitorEvent> ev;
    for (std::int64_t k = 0; k < 200; ++k) {
      const double stamp = 0.04 * static_cast<double>(k);
      m.on_broadcast(2, k, stamp, stamp + age_of(k));
      const auto e = m.advance(-1.0);
      ev.insert(ev.end(), e.begin(), e.end());
    }
    const nlohmann::ordered_json age = m.theory().summary_json()["age"];
    EXPECT_EQ(age["checked"].get<bool>(), with_limit);
    // The paper's graph has one edge out of robot 2, 2 → 3: it carries robot 2's ages.
    std::size_t edges = 0;
    for (const auto& e : age["edges"])
      if (e["from"].get<int>() == 2) {
        ++edges;
        EXPECT_EQ(e["to"].get<int>(), 3);
        EXPECT_EQ(e["ages"].get<int>(), 200);
        EXPECT_NEAR(e["max_age_s"].get<double>(), 0.08, 1e-12);
        // Type 7 at 0.99·199 = 197.01: between the 198th and 199th smallest, both 0.05.
        EXPECT_NEAR(e["p99_age_s"].get<double>(), 0.05, 1e-12);
      } else {
        EXPECT_EQ(e["ages"].get<int>(), 0) << e;  // nobody else spoke
      }
    EXPECT_EQ(edges, 1u);
    if (!with_limit) {
      EXPECT_EQ(count_rule(ev, "age"), 0u);
      EXPECT_EQ(m.violations("age"), 0u);
      continue;
    }
    // Once when the ages rose past 0.02 (k = 100), again after they held (k = 150).
    ASSERT_EQ(count_rule(ev, "age"), 2u);
    EXPECT_EQ(m.violations("age"), 11u);
    std::vector<MonitorEvent> fired;
    for (const auto& e : ev)
      if (e.rule == "age") fired.push_back(e);
    EXPECT_EQ(fired[0].robot, 2);
    EXPECT_DOUBLE_EQ(fired[0].t_s, 0.04 * 100);
    EXPECT_NEAR(fired[0].value, 0.05, 1e-12);
    EXPECT_DOUBLE_EQ(fired[0].limit, 0.02);
    EXPECT_DOUBLE_EQ(fired[1].t_s, 0.04 * 150);
    EXPECT_NEAR(fired[1].value, 0.08, 1e-12);
  }
}

TEST(MonitorRules, AnAgeTheTransportGivesReplacesTheTakeTimeAndAnUnknownOneIsNotCounted) {
  const Scenario s = testing::paper_scenario(Law::sampled);
  TheoryOptions o;
  o.twin = false;
  o.delay_breaking_point_s = 0.02;
  FleetMonitor m(s, MonitorLimits::of(s), o);
  m.on_broadcast(1, 0, 0.0, 0.5, 0.01);  // taken 0.5 s after its stamp, but at most 0.01 s old on arrival
  m.on_broadcast(1, 1, 0.04, 0.04, NAN);  // under sim time before the monitor's first look
  m.on_broadcast(1, 2, 0.08, 0.08, 0.03);
  const std::vector<MonitorEvent> ev = m.advance(-1.0);
  ASSERT_EQ(count_rule(ev, "age"), 1u);
  EXPECT_NEAR(ev.back().value, 0.03, 1e-15);
  const nlohmann::ordered_json age = m.theory().summary_json()["age"];
  for (const auto& e : age["edges"])
    if (e["from"].get<int>() == 1) {
      EXPECT_EQ(e["ages"].get<int>(), 2) << e;
      EXPECT_NEAR(e["max_age_s"].get<double>(), 0.03, 1e-15);
    }
}

// T0 = 0.02 < T1* = 0.0297: the sampled law's (sp-rho), V0(t_{k+1}) ≤ ϱ²V0(t_k), applies. On the
// library's own run it holds at every sample; a heading off by 0.5 rad at one output breaks it
// there (V0 jumps), once per spike.
TEST(MonitorRules, LyapunovFiresWhereTheLibrarysCheckOfSpRhoBreaksAndNeverOnTheLibrarysRun) {
  const PaperRun run([](Scenario& s) { s.controller.period_s = 0.02; });
  ASSERT_FALSE(run.rec.outcome.diverged);
  TheoryOptions o;
  o.twin = false;
  {
    FleetMonitor m(run.s, MonitorLimits::of(run.s), o);
    ASSERT_TRUE(m.theory().lyapunov_applies()) << m.theory().lyapunov_why_not();
    for (std::size_t j = 0; j < run.outputs(); ++j) run.feed(m, j);
    EXPECT_EQ(count_rule(m.advance(run.rec.t.back()), "lyapunov"), 0u);
    const nlohmann::ordered_json l = m.theory().summary_json()["lyapunov"];
    EXPECT_EQ(l["rule"]["claims"], nlohmann::ordered_json::array({"v0_contraction"})) << l.dump();
    EXPECT_EQ(l["checks"]["v0_contraction"]["comparisons"].get<std::size_t>(), run.outputs() - 1) << l.dump();
    EXPECT_EQ(m.violations("lyapunov"), 0u);
  }
  FleetMonitor m(run.s, MonitorLimits::of(run.s), o);
  auto spiked = [&](std::size_t j) { return std::abs(run.rec.t[j] - 10.0) < 1e-9 || std::abs(run.rec.t[j] - 15.0) < 1e-9; };
  for (std::size_t j = 0; j < run.outputs(); ++j) run.feed(m, j, spiked(j) ? 2 : -1, 0.0, std::nullopt, 0.5);
  const std::vector<MonitorEvent> ev = m.advance(run.rec.t.back());
  ASSERT_EQ(count_rule(ev, "lyapunov"), 2u);
  EXPECT_EQ(m.violations("lyapunov"), 2u);  // the spikes; the sample after each contracts again
  const auto& rows = m.theory().lyapunov();
  const double rho = m.theory().summary_json()["lyapunov"]["checks"]["rho"].get<double>();
  for (const auto& e : ev)
    if (e.rule == "lyapunov") {
      EXPECT_TRUE(std::abs(e.t_s - 10.0) < 1e-9 || std::abs(e.t_s - 15.0) < 1e-9) << e.t_s;
      EXPECT_EQ(e.robot, 0);
      const auto j = static_cast<std::size_t>(std::llround(e.t_s / 0.02));
      // The two sides of (sp-rho) at m = 1, with the library's tolerance (relative 1e-9 plus 1e-12).
      EXPECT_DOUBLE_EQ(e.value, rows[j].V0);
      EXPECT_NEAR(e.limit, rho * rho * rows[j - 1].V0 + 1e-9 * rows[j - 1].V0 + 1e-12, 1e-15);
      EXPECT_GT(e.value, e.limit);
      EXPECT_NE(e.detail.find("sp-rho"), std::string::npos) << e.detail;
    }
}

// The paper's T0 = 0.04 > T1*: no claim of the paper applies to the sampled law there, so the
// rule is reported not applicable, and the same spike fires nothing.
TEST(MonitorRules, LyapunovIsNotApplicableAboveT1StarAndThenNeverFires) {
  const PaperRun run;
  TheoryOptions o;
  o.twin = false;
  FleetMonitor m(run.s, MonitorLimits::of(run.s), o);
  EXPECT_FALSE(m.theory().lyapunov_applies());
  EXPECT_NE(m.theory().lyapunov_why_not().find("T0 ≥ T1*"), std::string::npos) << m.theory().lyapunov_why_not();
  for (std::size_t j = 0; j < run.outputs(); ++j)
    run.feed(m, j, std::abs(run.rec.t[j] - 10.0) < 1e-9 ? 2 : -1, 0.0, std::nullopt, 0.5);
  EXPECT_EQ(count_rule(m.advance(run.rec.t.back()), "lyapunov"), 0u);
  const nlohmann::ordered_json rule = m.theory().summary_json()["lyapunov"]["rule"];
  EXPECT_FALSE(rule["applies"].get<bool>());
  EXPECT_TRUE(rule["claims"].empty());
  EXPECT_EQ(m.violations("lyapunov"), 0u);
}

// A fleet whose nodes drop 30 % of what they receive with seed 7 (`cotrack launch --loss 0.3
// --seed 7`) is, at its best, the library's run with network.loss = 0.3 and seed = 7. Told so,
// the twin is that run (the same messages lost): E equal to rounding; left loss-free, it is
// the run without the losses and fires.
TEST(MonitorRules, TheTwinToldTheNodesSeededLossLosesTheSameMessages) {
  const PaperRun lossy([](Scenario& s) {
    s.imperfections.network.loss_model = LossModel::bernoulli;
    s.imperfections.network.loss_probability = 0.3;
    s.seed = 7;
  });
  const Scenario clean = testing::paper_scenario(Law::sampled);
  TheoryOptions told;
  told.fleet_loss = TheoryOptions::FleetLoss{0.3, 7};
  const Scenario ts = twin_scenario(clean, told);
  EXPECT_EQ(ts.imperfections.network.loss_model, LossModel::bernoulli);
  EXPECT_DOUBLE_EQ(ts.imperfections.network.loss_probability, 0.3);
  EXPECT_EQ(ts.seed, 7u);
  EXPECT_TRUE(twin_scenario(clean, TheoryOptions{}).imperfections.network.loss_model == LossModel::none);

  Scenario watched = clean;
  watched.simulation.t_final_s = 20.0;
  for (const bool is_told : {true, false}) {
    TheoryOptions o;
    o.twin_limit = 0.05;
    if (is_told) o.fleet_loss = told.fleet_loss;
    FleetMonitor m(watched, MonitorLimits::of(watched), o);
    for (std::size_t j = 0; j < lossy.outputs(); ++j) lossy.feed(m, j);
    const std::vector<MonitorEvent> ev = m.advance(lossy.rec.t.back());
    const nlohmann::ordered_json tw = m.theory().summary_json()["twin"];
    if (is_told) {
      EXPECT_EQ(count_rule(ev, "twin"), 0u) << tw.dump();
      EXPECT_LT(tw["max_difference"].get<double>(), 1e-9) << tw.dump();
      EXPECT_DOUBLE_EQ(tw["loss_modelled"].get<double>(), 0.3);
    } else {
      EXPECT_GE(count_rule(ev, "twin"), 1u) << tw.dump();  // 5 episodes above 0.05 m (max 0.50 m)
      EXPECT_GT(tw["max_difference"].get<double>(), 0.05) << tw.dump();
      EXPECT_DOUBLE_EQ(tw["loss_modelled"].get<double>(), 0.0);
    }
  }
}

}  // namespace
}  // namespace cotrack::runtime
