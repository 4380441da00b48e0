// `cotrack monitor` end to end on a loopback DDS domain: started before a sim-time launch of
// the paper's fleet, it hears it, reports a killed node stale within runtime.stale_after of the
// kill, and says nothing of a clean run (ages checked, the Lyapunov rule not applicable at the
// paper's T0); below T1* the Lyapunov rule holds on a clean launch and fires after a kill; the
// twin told the nodes' loss stays within its limit; without a fleet it names what never came.

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <optional>
#include <nlohmann/json.hpp>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include "support/child_process.hpp"
#include "support/loopback_dds.hpp"
#include "support/text_files.hpp"

namespace cotrack {
namespace {

namespace fs = std::filesystem;

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("cotrack-monitor-" + std::to_string(::getpid()) + "-" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

struct Watched {
  int monitor_status = -1, launch_status = -1;
  std::string monitor_log, launch_log;
  nlohmann::json report, summary;  // the monitor's, and the launch's summary.json
  std::vector<nlohmann::json> events;
};

/// `cotrack monitor --sim-time --duration D` started first, then `cotrack launch --sim-time
/// --real-time-factor 0 --duration D` plus `launch_extra` on the same domain. Both bounded.
Watched watch(const std::string& name, const std::vector<std::string>& launch_extra,
              const std::vector<std::string>& monitor_extra, const std::string& duration = "10") {
  testing::LoopbackDomain d;
  const fs::path dir = scratch(name);
  std::vector<std::string> mon{COTRACK_CLI, "monitor", "--domain", d.arg(), "--sim-time", "--duration", duration,
                               "--report", (dir / "monitor.json").string(), "--events",
                               (dir / "events.jsonl").string(), "--wait", "60"};  // bounded, and room for a sanitizer build
  mon.insert(mon.end(), monitor_extra.begin(), monitor_extra.end());
  testing::ChildProcess monitor(mon, dir / "monitor.log");
  std::vector<std::string> launch{COTRACK_CLI, "launch", "--out", (dir / "run").string(), "--domain", d.arg(),
                                  "--sim-time", "--real-time-factor", "0", "--duration", duration};
  launch.insert(launch.end(), launch_extra.begin(), launch_extra.end());
  testing::ChildProcess fleet(launch, dir / "launch.log");
  Watched w;
  const std::optional<int> ls = fleet.wait_exit(std::chrono::seconds(120));
  w.launch_status = ls ? *ls : fleet.stop();
  const std::optional<int> ms = monitor.wait_exit(std::chrono::seconds(10));
  w.monitor_status = ms ? *ms : monitor.stop();
  w.monitor_log = monitor.log();
  w.launch_log = fleet.log();
  if (fs::exists(dir / "monitor.json")) w.report = nlohmann::json::parse(testing::slurp(dir / "monitor.json"));
  if (fs::exists(dir / "run" / "summary.json"))
    w.summary = nlohmann::json::parse(testing::slurp(dir / "run" / "summary.json"));
  if (fs::exists(dir / "events.jsonl"))
    for (const std::string& line : testing::lines_of(testing::slurp(dir / "events.jsonl")))
      if (!line.empty()) w.events.push_back(nlohmann::json::parse(line));
  fs::remove_all(dir);
  return w;
}

TEST(Monitor, ReportsAKilledNodeStaleWithinStaleAfterOfTheKill) {
  const Watched w = watch("kill", {"--kill-node", "3@4"}, {"--fail-on", "stale"});
  ASSERT_EQ(w.launch_status, 0) << w.launch_log;
  EXPECT_EQ(w.monitor_status, 1) << w.monitor_log;  // --fail-on stale, and stale fired
  std::smatch killed_at;
  ASSERT_TRUE(std::regex_search(w.launch_log, killed_at, std::regex("t = ([0-9.]+) s: killed node 3"))) << w.launch_log;
  const double kill_s = std::stod(killed_at[1].str());
  std::vector<nlohmann::json> stale;
  for (const auto& e : w.events)
    if (e["rule"] == "stale") stale.push_back(e);
  ASSERT_EQ(stale.size(), 1u) << w.monitor_log;  // robot 3 only, once: it never spoke again
  EXPECT_EQ(stale[0]["robot"].get<int>(), 3);
  EXPECT_DOUBLE_EQ(stale[0]["limit"].get<double>(), 0.12);
  // Robot 3's last broadcast went out at most one sample after the kill was decided (0.2 s
  // allowed for the signal's delivery while the unpaced clock runs on, as in launch_test.cpp);
  // stale at the first t_k more than stale_after (3·T0) after it.
  const double t = stale[0]["t_s"].get<double>();
  EXPECT_GE(t, kill_s);
  EXPECT_LE(t, kill_s + 0.12 + 0.04 + 0.2) << w.monitor_log;
  EXPECT_NE(w.monitor_log.find("stale robot 3"), std::string::npos) << w.monitor_log;  // one line on stderr
  // The report: the whole run sampled, robot 3 silent from the kill on, the error risen.
  const auto& r = w.report;
  ASSERT_TRUE(r.is_object()) << w.monitor_log;
  EXPECT_EQ(r["ended"], "duration reached");
  EXPECT_EQ(r["samples"].get<int>(), 251) << r.dump();  // t = 0, 0.04, …, 10
  EXPECT_EQ(r["alarms"]["stale"]["fired"].get<int>(), 1);
  EXPECT_TRUE(r["failed"].get<bool>());
  for (const auto& s : r["senders"])
    if (s["robot"].get<int>() == 3) {
      EXPECT_LE(s["last_stamp_s"].get<double>(), kill_s + 0.2);
    }
  // E(10) as `cotrack launch` computes it from the same odometry (errors.csv's definition), and
  // risen: robot 3's base ran on alone on its last command (a clean run ends at 3.52 m).
  EXPECT_NEAR(r["final"]["max_error"].get<double>(), w.summary["final_max_error"].get<double>(), 1e-9);
  EXPECT_GT(r["final"]["max_error"].get<double>(), 5.0) << r.dump();
}

/// `cotrack analyze --json` of the paper's scenario (with its empirical limit), once.
const nlohmann::json& paper_analysis(fs::path* file = nullptr) {
  static const fs::path path = fs::temp_directory_path() / ("cotrack-monitor-analysis-" + std::to_string(::getpid()) + ".json");
  static const nlohmann::json j = [] {
    const testing::ChildResult r = testing::run_child({COTRACK_CLI, "analyze", "--json", path.string()});
    EXPECT_EQ(r.status, 0) << r.err;
    return nlohmann::json::parse(testing::slurp(path));
  }();
  if (file) *file = path;
  return j;
}

const std::string kEveryRule = "stale,sampling,age,loss,lyapunov,pe,saturation,approach,twin,error";
const std::string kLossStudy = COTRACK_SOURCE_DIR "/docs/robustness/loss-fine.csv";
const std::string kDelayStudy = COTRACK_SOURCE_DIR "/docs/robustness/delay-fine.csv";  // breaks at 0.02 s

TEST(Monitor, ACleanLockstepRunRaisesNoAlarm) {
  fs::path analysis;
  (void)paper_analysis(&analysis);
  const Watched w = watch("clean", {}, {"--fail-on", kEveryRule, "--analysis", analysis.string(), "--robustness", kLossStudy,
                                        "--robustness", kDelayStudy});
  ASSERT_EQ(w.launch_status, 0) << w.launch_log;
  EXPECT_EQ(w.monitor_status, 0) << w.monitor_log;
  EXPECT_TRUE(w.events.empty()) << w.monitor_log;
  const auto& r = w.report;
  ASSERT_TRUE(r.is_object()) << w.monitor_log;
  EXPECT_EQ(r["samples"].get<int>(), 251) << r.dump();
  for (const auto& [rule, a] : r["alarms"].items()) EXPECT_EQ(a["fired"].get<int>(), 0) << rule;
  EXPECT_FALSE(r["failed"].get<bool>());
  // Lockstep: every broadcast stamped t_k itself, none missing.
  for (const auto& s : r["senders"]) {
    EXPECT_EQ(s["broadcasts"].get<int>(), 251) << s.dump();
    EXPECT_LE(s["jitter_max_s"].get<double>(), 1e-9) << s.dump();
    EXPECT_EQ(s["samples_skipped"].get<int>(), 0) << s.dump();
  }
  // E(10) is the launch's, from the same odometry: 3.52 m (the paper's example is still converging).
  EXPECT_NEAR(r["final"]["max_error"].get<double>(), w.summary["final_max_error"].get<double>(), 1e-9);
  EXPECT_LT(r["final"]["max_error"].get<double>(), 4.0) << r.dump();
  // The hypotheses, every rule armed: the Lyapunov functions at every sample, T0 far inside
  // the empirical limit, no index missing, ω0 exciting, the twin (the sampled law) within its
  // limit of the fleet (the naive hold at the plant's 100 Hz: 0.7 mm, docs/runtime.md).
  const auto& th = r["theory"];
  EXPECT_TRUE(th["lyapunov"]["available"].get<bool>()) << th.dump();
  EXPECT_EQ(th["lyapunov"]["samples"].get<int>(), 251);
  EXPECT_NEAR(th["sampling_limits"]["empirical_limit_s"].get<double>(),
              paper_analysis()["sampling"]["empirical_limit"].get<double>(), 1e-12);
  EXPECT_DOUBLE_EQ(th["sampling_limits"]["loss_breaking_point"].get<double>(), 0.08);
  for (const auto& s : th["sampling_limits"]["senders"]) EXPECT_EQ(s["sample_indices_missing"].get<int>(), 0) << s;
  EXPECT_TRUE(th["pe"]["checked"].get<bool>());
  EXPECT_GE(th["pe"]["min_integral"].get<double>(), th["pe"]["mu"].get<double>());
  ASSERT_TRUE(th["twin"]["available"].get<bool>()) << th.dump();
  EXPECT_EQ(th["twin"]["samples_compared"].get<int>(), 251);
  EXPECT_LT(th["twin"]["max_difference"].get<double>(), 0.01) << th.dump();
  // Ages checked against delay-fine.csv's breaking point on every edge, each sender's every
  // broadcast but its first (taken before the monitor's first look at the clock, or on it).
  EXPECT_TRUE(th["age"]["checked"].get<bool>());
  EXPECT_NEAR(th["age"]["delay_breaking_point_s"].get<double>(), 0.02, 1e-12);
  ASSERT_EQ(th["age"]["edges"].size(), 6u) << th.dump();
  for (const auto& e : th["age"]["edges"]) {
    EXPECT_GE(e["ages"].get<int>(), 240) << e;
    EXPECT_LE(e["max_age_s"].get<double>(), 0.02) << e;
  }
  // T0 = 0.04 is above T1* = 0.0297: (sp-rho) is not proven there, so no claim is checked.
  EXPECT_FALSE(th["lyapunov"]["rule"]["applies"].get<bool>()) << th.dump();
  EXPECT_NE(th["lyapunov"]["rule"]["why_not"].get<std::string>().find("T1*"), std::string::npos);
}

// T0 = 0.02 < T1* (the paper's example at half its period): (sp-rho) applies, and the fleet's
// V0 contracts by ϱ² at every sample as the theorem says — until a node is killed, when robot
// 3's base runs on alone on its last command and V0 grows.
TEST(Monitor, BelowT1StarTheLyapunovRuleHoldsOnACleanLaunchAndFiresOnceANodeIsKilled) {
  const std::vector<std::string> half{"--set", "controller.period=0.02"};
  const Watched clean = watch("lyap-clean", half, {"--set", "controller.period=0.02", "--fail-on", "lyapunov"});
  ASSERT_EQ(clean.launch_status, 0) << clean.launch_log;
  EXPECT_EQ(clean.monitor_status, 0) << clean.monitor_log;
  const auto& l = clean.report["theory"]["lyapunov"];
  ASSERT_TRUE(l["rule"]["applies"].get<bool>()) << clean.report.dump();
  EXPECT_EQ(l["checks"]["v0_contraction"]["comparisons"].get<int>(), 500) << l.dump();  // t = 0, 0.02, …, 10
  EXPECT_EQ(l["checks"]["v0_contraction"]["violations"].get<int>(), 0) << l.dump();
  EXPECT_EQ(clean.report["alarms"]["lyapunov"]["fired"].get<int>(), 0);

  std::vector<std::string> kill = half;
  kill.insert(kill.end(), {"--kill-node", "3@4"});
  const Watched killed = watch("lyap-kill", kill, {"--set", "controller.period=0.02", "--fail-on", "lyapunov"});
  ASSERT_EQ(killed.launch_status, 0) << killed.launch_log;
  EXPECT_EQ(killed.monitor_status, 1) << killed.monitor_log;
  std::smatch at;
  ASSERT_TRUE(std::regex_search(killed.launch_log, at, std::regex("t = ([0-9.]+) s: killed node 3"))) << killed.launch_log;
  const double kill_s = std::stod(at[1].str());
  std::optional<double> first;
  for (const auto& e : killed.events)
    if (e["rule"] == "lyapunov" && !first) {
      first = e["t_s"].get<double>();
      EXPECT_GT(e["value"].get<double>(), e["limit"].get<double>()) << e;
      EXPECT_NE(e["detail"].get<std::string>().find("sp-rho"), std::string::npos) << e;
    }
  ASSERT_TRUE(first) << killed.monitor_log;
  EXPECT_GT(*first, kill_s - 0.02) << killed.monitor_log;  // not before robot 3 stopped listening
  EXPECT_NE(killed.monitor_log.find("lyapunov leader"), std::string::npos) << killed.monitor_log;
}

// --loss drops at the receiving node's receive step: the monitor hears every broadcast
// itself, so what it observes of the senders (gaps in their sample indices) is 0 lost, and
// the rate is measured where the drops happen — the nodes' own counts in the launch's
// summary.json (launch.nodes): of the broadcasts that reached a node, `dropped` by --loss and
// `received` (kept). n = received + dropped Bernoulli trials, SE = √(p(1−p)/n). (The nodes'
// missed_by_neighbour, latches without j's sample, runs a little higher — 574 against 535
// drops with seed 1 — and is not the drop rate.)
//
// The twin, told the nodes' --loss and --seed, is `cotrack run` with the same messages lost. The
// nodes' stale rule is the one thing it does not run (a neighbour silent for more than
// runtime.stale_after = 3·T0, four drops in a row, 0.3⁴ of the latches, is left out of the
// sums; the simulator keeps it): at the default the fleet left the twin by 0.40 m against a
// limit of 0.116 (seed 7), so this test sets stale_after long, on the launch and the monitor.
TEST(Monitor, ThirtyPercentLossIsMeasuredAtTheReceiversWithinFourStandardErrors) {
  const Watched w = watch("loss", {"--loss", "0.3", "--seed", "7", "--set", "runtime.stale_after=1e9"},
                          {"--robustness", kLossStudy, "--loss", "0.3", "--seed", "7", "--set",
                           "runtime.stale_after=1e9", "--fail-on", "twin"});
  ASSERT_EQ(w.launch_status, 0) << w.launch_log;
  const auto& r = w.report;
  ASSERT_TRUE(r.is_object()) << w.monitor_log;
  for (const auto& s : r["theory"]["sampling_limits"]["senders"]) {
    EXPECT_EQ(s["sample_indices_missing"].get<int>(), 0) << s;
    EXPECT_EQ(s["sample_indices_heard"].get<int>(), 251) << s;
  }
  EXPECT_EQ(r["alarms"]["loss"]["fired"].get<int>(), 0);  // the senders lost nothing
  double dropped = 0, trials = 0;
  const auto& nodes = w.summary["launch"]["nodes"];
  ASSERT_EQ(nodes.size(), 4u) << w.summary.dump();
  for (const auto& n : nodes) {
    dropped += n["dropped"].get<double>();
    trials += n["received"].get<double>() + n["dropped"].get<double>();
  }
  ASSERT_GT(trials, 1000);
  const double p = dropped / trials, se = std::sqrt(0.3 * 0.7 / trials);
  EXPECT_NEAR(p, 0.3, 4 * se) << dropped << " of " << trials;
  // The twin lost what the nodes lost: within its limit at every sample (measured 0.022 m
  // against 0.116), so `twin` did not fire.
  const auto& tw = r["theory"]["twin"];
  ASSERT_TRUE(tw["available"].get<bool>()) << tw.dump();
  EXPECT_DOUBLE_EQ(tw["loss_modelled"].get<double>(), 0.3);
  EXPECT_EQ(tw["samples_compared"].get<int>(), 251);
  EXPECT_LT(tw["max_difference"].get<double>(), tw["limit"].get<double>()) << tw.dump();
  EXPECT_EQ(r["alarms"]["twin"]["fired"].get<int>(), 0) << w.monitor_log;
  EXPECT_EQ(w.monitor_status, 0) << w.monitor_log;
}

// controller.period beyond the empirical limit (and the θ-limit: the headings diverge), from
// analyze's own JSON: the sampling alarm fires at the first interval, long before E passes the
// divergence bound (lowered to 1000 so that 30 s of the run reach it: E(t) of `cotrack run` at
// T0 = 4 s passes 1000 at about 21 s).
TEST(Monitor, APeriodBeyondTheEmpiricalLimitFiresBeforeTheErrorPassesTheDivergenceBound) {
  fs::path analysis;
  const nlohmann::json& a = paper_analysis(&analysis);
  const double empirical = a["sampling"]["empirical_limit"].get<double>(), theta = a["sampling"]["theta_limit"].get<double>();
  const double period = 4.0;
  ASSERT_GT(period, theta);
  ASSERT_GT(theta, empirical);
  const std::vector<std::string> set{"--set", "controller.period=4", "--set", "simulation.divergence_bound=1000"};
  std::vector<std::string> mon = set;
  for (const std::string& x : {std::string("--analysis"), analysis.string(), std::string("--fail-on"), std::string("sampling")})
    mon.push_back(x);
  const Watched w = watch("diverge", set, mon, "30");
  EXPECT_EQ(w.launch_status, 1) << w.launch_log;  // the launch says the fleet diverged
  EXPECT_NE(w.launch_log.find("DIVERGED"), std::string::npos) << w.launch_log;
  EXPECT_EQ(w.monitor_status, 1) << w.monitor_log;
  std::optional<double> sampling_at, error_at;
  for (const auto& e : w.events) {
    if (e["rule"] == "sampling" && !sampling_at && e["limit"].get<double>() == empirical) {
      sampling_at = e["t_s"].get<double>();
      EXPECT_DOUBLE_EQ(e["value"].get<double>(), period);
    }
    if (e["rule"] == "error" && !error_at) error_at = e["t_s"].get<double>();
  }
  ASSERT_TRUE(sampling_at) << w.monitor_log;
  ASSERT_TRUE(error_at) << w.monitor_log;  // it did diverge
  EXPECT_NEAR(*sampling_at, period, 1e-9);  // sample 1's stamp
  EXPECT_LT(*sampling_at, *error_at);
  EXPECT_NE(w.monitor_log.find("sampling robot"), std::string::npos) << w.monitor_log;
  // Beyond T1* no claim of the Lyapunov functions is proven for the sampled law: the rule is
  // not applicable, so a diverging fleet fires `sampling` and `error`, never `lyapunov`.
  const auto& rule = w.report["theory"]["lyapunov"]["rule"];
  EXPECT_FALSE(rule["applies"].get<bool>()) << w.report.dump();
  EXPECT_NE(rule["why_not"].get<std::string>().find("T1*"), std::string::npos) << rule;
  EXPECT_EQ(w.report["alarms"]["lyapunov"]["fired"].get<int>(), 0);
  EXPECT_NE(w.monitor_log.find("lyapunov not applicable"), std::string::npos) << w.monitor_log;
}

TEST(Monitor, SigtermWhileItWatchesWritesItsFiles) {
  testing::LoopbackDomain d;
  const fs::path dir = scratch("term");
  testing::ChildProcess monitor({COTRACK_CLI, "monitor", "--domain", d.arg(), "--sim-time", "--wait", "20", "--report",
                                 (dir / "monitor.json").string(), "--events", (dir / "events.jsonl").string()},
                                dir / "monitor.log");
  testing::ChildProcess fleet({COTRACK_CLI, "launch", "--out", (dir / "run").string(), "--domain", d.arg(),
                               "--sim-time", "--duration", "60"},  // paced: runs far longer than this test
                              dir / "launch.log");
  ASSERT_TRUE(testing::wait_for([&] { return monitor.log().find("hearing the fleet") != std::string::npos; },
                                std::chrono::seconds(20)))
      << monitor.log() << fleet.log();
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  const int status = monitor.stop();  // SIGTERM to the monitor's pid
  EXPECT_FALSE(monitor.was_killed());
  EXPECT_EQ(status, 0) << monitor.log();
  fleet.stop();
  ASSERT_TRUE(fs::exists(dir / "monitor.json")) << monitor.log();
  ASSERT_TRUE(fs::exists(dir / "events.jsonl")) << monitor.log();  // no alarm: empty, but there
  const nlohmann::json r = nlohmann::json::parse(testing::slurp(dir / "monitor.json"));
  EXPECT_EQ(r["ended"], "interrupted");
  EXPECT_GT(r["samples"].get<int>(), 0) << r.dump();
  fs::remove_all(dir);
}

TEST(Monitor, WithoutAFleetItNamesWhatNeverCameAndWritesNothing) {
  testing::LoopbackDomain d;
  const fs::path dir = scratch("none");
  testing::ChildProcess monitor({COTRACK_CLI, "monitor", "--domain", d.arg(), "--sim-time", "--wait", "1", "--report",
                                 (dir / "monitor.json").string(), "--events", (dir / "events.jsonl").string()},
                                dir / "monitor.log");
  const std::optional<int> st = monitor.wait_exit(std::chrono::seconds(15));
  ASSERT_TRUE(st) << monitor.log();
  EXPECT_EQ(*st, 1) << monitor.log();
  EXPECT_NE(monitor.log().find("no time origin on rt/cotrack/origin"), std::string::npos) << monitor.log();
  EXPECT_FALSE(fs::exists(dir / "monitor.json"));
  EXPECT_FALSE(fs::exists(dir / "events.jsonl"));
  for (const auto& f : fs::directory_iterator(dir)) EXPECT_EQ(f.path().filename(), "monitor.log");  // no temporaries
  fs::remove_all(dir);
}

TEST(Monitor, AnUnknownRuleIsBadInputNamingTheOption) {
  const testing::ChildResult r = testing::run_child({COTRACK_CLI, "monitor", "--fail-on", "stale,bogus"});
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("--fail-on"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("bogus"), std::string::npos) << r.err;
}

// TurtleBot3 Burgers (wheels up to 0.22/0.033 rad/s, a safety radius of 0.105 m): the law asks
// more than the wheels give for the first seconds, and robots 1 and 3 start close
// (scenarios/turtlebot3.yaml). The monitor reads the robots' cmd_vel over DDS for it.
TEST(Monitor, SaturatingBurgersFireSaturationFromTheirCmdVelAndTheirCloseStartFiresApproach) {
  const std::string tb3 = COTRACK_SOURCE_DIR "/scenarios/turtlebot3.yaml";
  const Watched w = watch("tb3", {tb3}, {tb3, "--fail-on", "saturation"});
  ASSERT_EQ(w.launch_status, 0) << w.launch_log;
  EXPECT_EQ(w.monitor_status, 1) << w.monitor_log;
  const double limit = 0.22 / 0.033;
  std::size_t saturation = 0, approach = 0;
  for (const auto& e : w.events) {
    if (e["rule"] == "saturation") {
      ++saturation;
      EXPECT_GT(e["value"].get<double>(), limit);
      EXPECT_NEAR(e["limit"].get<double>(), limit, 1e-12);
    }
    if (e["rule"] == "approach") {
      ++approach;
      EXPECT_LT(e["value"].get<double>(), 0.21);
    }
  }
  EXPECT_GE(saturation, 1u) << w.monitor_log;
  EXPECT_GE(approach, 1u) << w.monitor_log;
  const auto& th = w.report["theory"];
  ASSERT_TRUE(th.contains("saturation")) << w.report.dump();
  EXPECT_GT(th["saturation"]["commands"].get<int>(), 100) << th.dump();  // at least one per robot and sample (10 Hz)
  EXPECT_DOUBLE_EQ(th["approach"]["safety_radius_m"].get<double>(), 0.105);
}

TEST(Monitor, ABadAnalysisOrRobustnessFileIsBadInputNamingFileAndKey) {
  const fs::path dir = scratch("badfiles");
  testing::write_text(dir / "a.json", "{\"sampling\": {\"theta_limit\": 1.8}}");
  testing::write_text(dir / "r.csv", "run,seed,network.loss,final_error\n0,1,0.1,oops\n");
  testing::ChildResult r = testing::run_child({COTRACK_CLI, "monitor", "--analysis", (dir / "a.json").string()});
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("a.json"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("sampling.empirical_limit"), std::string::npos) << r.err;
  r = testing::run_child({COTRACK_CLI, "monitor", "--robustness", (dir / "r.csv").string()});
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("r.csv"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("network.loss"), std::string::npos) << r.err;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace cotrack
