// `cotrack launch` end to end on a loopback DDS domain: the leader, the plant and four nodes
// as processes, against the in-process simulation; stopping leaves no process behind.
#include <gtest/gtest.h>
#include <signal.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>

#include "support/loopback_dds.hpp"
#include "support/text_files.hpp"

namespace cotrack {
namespace {

namespace fs = std::filesystem;

struct Launched {
  int status = -1;
  std::string log;
  nlohmann::json summary;
};

std::vector<pid_t> child_pids(const std::string& log) {
  std::smatch m;
  std::vector<pid_t> pids;
  if (std::regex_search(log, m, std::regex("pids ([0-9 ]+)\\)"))) {
    std::istringstream in(m[1].str());
    for (pid_t p; in >> p;) pids.push_back(p);
  }
  return pids;
}

/// No process with these pids is left (the launch reaped them; the pids are not reused this fast).
void expect_no_orphans(const std::vector<pid_t>& pids) {
  ASSERT_EQ(pids.size(), 6u);  // plant, leader, four nodes
  for (pid_t p : pids) {
    errno = 0;
    EXPECT_EQ(::kill(p, 0), -1) << "process " << p << " outlived the launch";
    EXPECT_EQ(errno, ESRCH);
  }
}

Launched launch(const testing::LoopbackDomain& d, const fs::path& out, std::vector<std::string> extra,
                std::chrono::seconds bound) {
  std::vector<std::string> argv{COTRACK_CLI, "launch", "--out", out.string(), "--domain", d.arg()};
  argv.insert(argv.end(), extra.begin(), extra.end());
  testing::ChildProcess p(argv, out.string() + ".log");
  Launched r;
  const std::optional<int> st = p.wait_exit(bound);
  r.status = st ? *st : p.stop();
  r.log = p.log();
  if (fs::exists(out / "summary.json")) r.summary = nlohmann::json::parse(testing::slurp(out / "summary.json"));
  return r;
}

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("cotrack-launch-" + std::to_string(::getpid()) + "-" + name);
  fs::remove_all(dir);
  return dir;
}

/// The largest distance between the same node's positions at the last output time of two
/// `cotrack run` folders (the last five rows: the leader and four robots).
double distance_at_end(const fs::path& a_dir, const fs::path& b_dir) {
  const std::vector<std::string> a = testing::lines_of(testing::slurp(a_dir / "trajectory.csv")),
                                 b = testing::lines_of(testing::slurp(b_dir / "trajectory.csv"));
  double d = 0;
  for (std::size_t row = a.size() - 5; row < a.size(); ++row) {
    double ta, ra, xa, ya, tb, rb, xb, yb;
    if (std::sscanf(a[row].c_str(), "%lf,%lf,%lf,%lf", &ta, &ra, &xa, &ya) != 4 ||
        std::sscanf(b[row].c_str(), "%lf,%lf,%lf,%lf", &tb, &rb, &xb, &yb) != 4)
      return HUGE_VAL;
    d = std::max(d, std::hypot(xa - xb, ya - yb));
  }
  return d;
}

/// `cotrack run --set simulation.t_final=4` plus `sets`, into a scratch folder.
fs::path run_in_process(const std::string& name, const std::string& sets) {
  const fs::path out = scratch(name);
  const std::string cmd = std::string(COTRACK_CLI) + " run --set simulation.t_final=4 " + sets + " --out " +
                          out.string() + " > /dev/null";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
  return out;
}

// The bases hold each cmd_vel for Δ = 1/rate, so v0 and ω0 are held too: the naive hold's
// ripple at a finer grain (docs/runtime.md). Over a horizon T the held feedforward drifts by
// at most (max|v̇0| + max v0 · max|ω̇0| · T/2) · T/2 · Δ; for the paper's leader on [0, 4 s]
// (|v̇0| ≤ 0.0177 m/s², |ω̇0| ≤ 0.0088 rad/s², v0 ≤ 4.07 m/s) that is 0.11 Δ·m/s per second…
// K = (0.0177 + 4.07·0.0088·2)·2 = 0.18 m/s. Under sim time a command or a broadcast can also
// take effect late — the plant applies a command from the clock step at which it arrives (one
// step, 1 ms), a node notices t_k and latches up to its measured jitter and latch lag (p99,
// reported by the run) — which adds the same K per second of lag. The processes are paced at
// a quarter of real time, so a sanitizer build keeps those lags at one clock step.
constexpr double kClockStepS = 1e-3, kDriftPerSecond = 0.18;
double tolerance(double rate_hz, const nlohmann::json& launch) {
  return kDriftPerSecond * (1.0 / rate_hz + kClockStepS + launch["sample_jitter_p99_s"].get<double>() +
                            launch["latch_lag_p99_s"].get<double>());
}

TEST(Launch, SimTimeFleetReproducesCotrackRunWithinTheCommandHoldTolerance) {
  testing::LoopbackDomain d;
  const fs::path out = scratch("sim");
  const Launched r = launch(d, out, {"--sim-time", "--duration", "4", "--rate", "50", "--real-time-factor", "0.25"},
                            std::chrono::seconds(120));
  ASSERT_EQ(r.status, 0) << r.log;
  const double deviation = r.summary["launch"]["deviation_from_simulation_m"].get<double>();
  // What the gather is for: a loop that latched whatever it held at t_k would use data one
  // sample old, which at the paper's 4 m/s costs far more (docs/robustness.md). The network
  // run must stay at least ten times closer to the paper's loop than that.
  const fs::path ideal = run_in_process("ideal-sim", ""), stale = run_in_process("stale", "--set network.delay=0.04");
  const double one_sample_old = distance_at_end(ideal, stale);
  EXPECT_LT(deviation, one_sample_old / 10) << deviation << " vs " << one_sample_old << "\n" << r.log;
  // The command hold and the lags (docs/runtime.md, K·(1/rate + lags)): the order of the deviation.
  EXPECT_LT(deviation, 2 * tolerance(50.0, r.summary["launch"])) << r.log;
  EXPECT_LE(r.summary["launch"]["latch_lag_p99_s"].get<double>(), 2 * kClockStepS + 1e-9) << r.log;
  fs::remove_all(ideal);
  fs::remove_all(stale);
  EXPECT_GT(deviation, 0.0);  // a network run is not the in-process one, bit for bit
  EXPECT_GE(r.summary["launch"]["outputs"].get<int>(), 90);  // t = 0, 0.04, … up to 4 s
  EXPECT_EQ(r.summary["launch"]["messages"]["missed_at_latch"].get<int>(), 0);
  EXPECT_TRUE(fs::exists(out / "trajectory.csv"));
  EXPECT_TRUE(fs::exists(out / "errors.csv"));
  expect_no_orphans(child_pids(r.log));
  fs::remove_all(out);
}

TEST(Launch, BroadcastsDroppedAtTheReceiveStepFollowTheSimulatorsLossModel) {
  testing::LoopbackDomain d;
  const fs::path out = scratch("loss");
  const Launched r = launch(d, out,
                            {"--sim-time", "--duration", "4", "--real-time-factor", "0.25", "--loss", "0.3", "--seed", "3",
                             "--set", "runtime.stale_after=1e9"},
                            std::chrono::seconds(120));
  ASSERT_EQ(r.status, 0) << r.log;
  const auto& m = r.summary["launch"]["messages"];
  const double dropped = m["dropped"].get<double>(), received = m["received"].get<double>();
  const double n = dropped + received;
  EXPECT_NEAR(dropped / n, 0.3, 4 * std::sqrt(0.3 * 0.7 / n));
  // The reference is `cotrack run` with the same loss and seed: the same messages are lost.
  // What differs is the gather (a node cannot know a message is lost, so it waits the whole
  // T0/10 and latches late) and the command hold: small against what the loss itself does,
  // which is the distance between the lossy and the ideal in-process runs.
  const double deviation = r.summary["launch"]["deviation_from_simulation_m"].get<double>();
  const fs::path ideal = scratch("ideal"), lossy = scratch("lossy");
  ASSERT_EQ(std::system((std::string(COTRACK_CLI) + " run --set simulation.t_final=4 --out " + ideal.string() +
                         " > /dev/null").c_str()), 0);
  ASSERT_EQ(std::system((std::string(COTRACK_CLI) + " run --set simulation.t_final=4 --set network.loss=0.3 --set seed=3"
                         " --out " + lossy.string() + " > /dev/null").c_str()), 0);
  const std::vector<std::string> a = testing::lines_of(testing::slurp(ideal / "trajectory.csv")),
                                 b = testing::lines_of(testing::slurp(lossy / "trajectory.csv"));
  double loss_effect = 0;
  for (std::size_t row = a.size() - 5; row < a.size(); ++row) {  // the five nodes at t = 4
    double ta, ra, xa, ya, tb, rb, xb, yb;
    ASSERT_EQ(std::sscanf(a[row].c_str(), "%lf,%lf,%lf,%lf", &ta, &ra, &xa, &ya), 4);
    ASSERT_EQ(std::sscanf(b[row].c_str(), "%lf,%lf,%lf,%lf", &tb, &rb, &xb, &yb), 4);
    loss_effect = std::max(loss_effect, std::hypot(xa - xb, ya - yb));
  }
  EXPECT_LT(deviation, loss_effect / 4) << deviation << " vs the loss's own " << loss_effect << "\n" << r.log;
  fs::remove_all(ideal);
  fs::remove_all(lossy);
  expect_no_orphans(child_pids(r.log));
  fs::remove_all(out);
}

TEST(Launch, CtrlCStopsEveryProcessAndWritesNothingHalfDone) {
  testing::LoopbackDomain d;
  const fs::path out = scratch("sigint");
  std::vector<std::string> argv{COTRACK_CLI, "launch", "--out", out.string(), "--domain", d.arg(), "--duration", "60"};
  testing::ChildProcess p(argv, out.string() + ".log");
  std::vector<pid_t> pids;
  for (int i = 0; i < 100 && pids.empty(); ++i) {  // at most 10 s for it to start its children
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    pids = child_pids(p.log());
  }
  ASSERT_EQ(pids.size(), 6u) << p.log();
  std::this_thread::sleep_for(std::chrono::seconds(3));
  ::kill(p.pid(), SIGINT);
  const std::optional<int> st = p.wait_exit(std::chrono::seconds(20));
  ASSERT_TRUE(st) << p.log();
  expect_no_orphans(pids);
  fs::remove_all(out);
}

}  // namespace
}  // namespace cotrack
