// The embedded scenario outside the paper's comfort zone, tried as a new user would with
// --set: each gives an answer (a report, a note, a refusal naming the key to change or a
// run that stops as diverged), never an internal error or a hang. Every wait is bounded.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "cli/cli_support.hpp"
#include "support/child_process.hpp"

namespace {

namespace fs = std::filesystem;
using cotrack::testing::ChildLimits;
using cotrack::testing::ChildResult;
using cotrack::testing::run_cotrack;
using cotrack::testing::TempDir;


bool has(const std::string& text, const std::string& fragment) { return text.find(fragment) != std::string::npos; }

TEST(ComfortZoneCli, AStraightLineLeaderIsReportedNotFatal) {
  const ChildResult r = run_cotrack({"analyze", "--no-empirical", "--set", "leader.omega=0"});
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_FALSE(has(r.err, "internal error")) << r.err;
  EXPECT_TRUE(has(r.out, "not persistently exciting")) << r.out;
  EXPECT_TRUE(has(r.out, "μ = 0 for every T")) << r.out;
  EXPECT_TRUE(has(r.out, "need not converge")) << r.out;
  // What exists without Assumption 2: the graph, T1* and the θ-limit.
  EXPECT_TRUE(has(r.out, "λmin(Q) = 0.481451")) << r.out;
  EXPECT_TRUE(has(r.out, "T1* = 0.0297381 s")) << r.out;
  EXPECT_TRUE(has(r.out, "θ-limit  = 1.84081 s")) << r.out;
  // Each section that Assumption 2 empties says so under its heading (issue 19: analyze says why).
  EXPECT_TRUE(has(r.out, "Constants (Claim 1, Theorems 1–3):\n  (empty: ")) << r.out;
  EXPECT_TRUE(has(r.out, "T2*, T*: ")) << r.out;
  EXPECT_TRUE(has(r.out, "Assumption 2 (persistent excitation) fails")) << r.out;
}

TEST(ComfortZoneCli, AStraightLineRunSaysLateralErrorNeedNotConverge) {
  TempDir tmp;
  const ChildResult r = run_cotrack({"run", "--set", "leader.omega=0", "--out", (tmp.path() / "out").string()});
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(has(r.out, "lateral error need not converge")) << r.out;
  // The paper's own leader gets no such note.
  const ChildResult paper = run_cotrack({"run", "--out", (tmp.path() / "paper").string()});
  EXPECT_EQ(paper.status, 0) << paper.err;
  EXPECT_FALSE(has(paper.out, "need not converge")) << paper.out;
}

TEST(ComfortZoneCli, SineLeaderIsPersistentlyExciting) {
  const ChildResult r = run_cotrack({"analyze", "--no-empirical", "--set", "leader.omega=sin(t)"});
  EXPECT_EQ(r.status, 0) << r.err;
  // T = 2π/ω̄ = 2π, μ = π (the paper's windows start at t >= 0).
  EXPECT_TRUE(has(r.out, "T  = 6.28319 s (default 2π/ω̄),  μ = inf_(t≥0) ∫_t^(t+T) ω0² = 3.14159   pass")) << r.out;
  EXPECT_TRUE(has(r.out, "T1* = ")) << r.out;
}

TEST(ComfortZoneCli, AFastTurningLeaderIsRefusedUpFront) {
  const ChildResult r = run_cotrack({"analyze", "--no-empirical", "--set", "leader.omega=1e6"}, 30);
  EXPECT_FALSE(r.timed_out);
  EXPECT_EQ(r.status, 2);
  EXPECT_TRUE(has(r.err, "<embedded paper scenario>: leader.omega: the leader would turn about 1e+08 rad")) << r.err;
  EXPECT_TRUE(has(r.err, "--force")) << r.err;
  EXPECT_LT(r.elapsed_s, 5.0);
  TempDir tmp;
  const ChildResult run = run_cotrack({"run", "--set", "leader.omega=1e6", "--out", (tmp.path() / "out").string()}, 30);
  EXPECT_EQ(run.status, 2);
  EXPECT_TRUE(has(run.err, "leader.omega: ")) << run.err;
  EXPECT_FALSE(fs::exists(tmp.path() / "out"));
}

TEST(ComfortZoneCli, AStiffHeadingGainStopsAsDivergedAndSaysWhy) {
  TempDir tmp;
  const fs::path out = tmp.path() / "out";
  const ChildResult r = run_cotrack({"run", "--set", "controller.komega=1e6", "--out", out.string()}, 60);
  EXPECT_FALSE(r.timed_out);
  EXPECT_EQ(r.status, 1) << r.err;  // diverged: the outputs up to there are kept
  EXPECT_TRUE(has(r.err, "beyond the heading limit")) << r.err;
  EXPECT_TRUE(has(r.err, "controller.komega")) << r.err;
  EXPECT_TRUE(has(r.out, "DIVERGED")) << r.out;
  EXPECT_TRUE(fs::exists(out / "summary.json"));
  EXPECT_LT(r.elapsed_s, 10.0);
}

TEST(ComfortZoneCli, AStiffContinuousLawIsRefusedNamingTheGain) {
  // Dormand–Prince needs h·|λ| < 3.3: kω = 1e6 on this graph is about 5e8 robot-steps.
  TempDir tmp;
  const ChildResult r = run_cotrack({"run", "--set", "controller.law=continuous", "--set", "controller.komega=1e6", "--out",
                             (tmp.path() / "out").string()});
  EXPECT_EQ(r.status, 2);
  EXPECT_TRUE(has(r.err, "<embedded paper scenario>: controller.komega: cotrack run would simulate 4.85e+08 robot-samples"))
      << r.err;
  EXPECT_FALSE(fs::exists(tmp.path() / "out"));
}

TEST(ComfortZoneCli, ManyRobotsSkipOrRefuseTheCubicDecompositions) {
  // 1001 robots in a chain: validate skips the dense O(N^3) eigenvalues, analyze refuses them.
  TempDir tmp;
  std::string text = "name: chain\nleader: {pose: [0, 0, 0], v: 1, omega: 0.5}\nrobots:\n";
  std::string edges = "graph:\n  edges:\n";
  for (int i = 1; i <= 1001; ++i) {
    text += "  - {id: " + std::to_string(i) + ", pose: [0, " + std::to_string(-i) + ", 0]}\n";
    edges += "    - [" + std::to_string(i - 1) + ", " + std::to_string(i) + "]\n";
  }
  text += edges + "controller: {law: sampled, kv: 1, komega: 0.5, period: 0.1}\nsimulation: {t_final: 1}\n";
  const fs::path file = tmp.path() / "chain.yaml";
  std::ofstream(file) << text;
  const ChildResult v = run_cotrack({"validate", file.string()}, 30);
  EXPECT_EQ(v.status, 0) << v.err;
  EXPECT_TRUE(has(v.out, "not computed for 1001 robots")) << v.out;
  EXPECT_LT(v.elapsed_s, 5.0);
  const ChildResult a = run_cotrack({"analyze", "--no-empirical", file.string()}, 30);
  EXPECT_EQ(a.status, 2);
  EXPECT_TRUE(has(a.err, file.string() + ": robots: cotrack analyze would decompose dense 1001x1001 matrices")) << a.err;
}

}  // namespace
