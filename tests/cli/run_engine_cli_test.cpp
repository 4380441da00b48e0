// `cotrack run --engine auto|general|fleet` (sim/run.hpp): auto takes the fleet engine where it
// is exact, general writes what `cotrack run` always wrote, fleet refuses what it cannot run.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "cli/cli_support.hpp"
#include "support/child_process.hpp"
#include "support/text_files.hpp"

namespace {

namespace fs = std::filesystem;
using cotrack::testing::ChildLimits;
using cotrack::testing::ChildResult;
using cotrack::testing::run_cotrack;
using cotrack::testing::slurp;
using cotrack::testing::TempDir;


bool has(const std::string& text, const std::string& fragment) { return text.find(fragment) != std::string::npos; }

/// The first column (t) of every row of a CSV.
std::vector<std::string> times_of(const std::string& csv) {
  std::vector<std::string> t;
  for (const std::string& line : cotrack::testing::lines_of(csv)) t.push_back(line.substr(0, line.find(',')));
  return t;
}

TEST(RunEngineCli, AutoTakesTheFleetEngineOnThePaperScenarioWithTheSameOutputTimes) {
  TempDir tmp;
  const std::string paper = std::string(COTRACK_SOURCE_DIR) + "/scenarios/paper.yaml";
  const ChildResult a = run_cotrack({"run", paper, "--set", "simulation.t_final=10", "--out", (tmp.path() / "auto").string()});
  ASSERT_EQ(a.status, 0) << a.err;
  const ChildResult g = run_cotrack({"run", paper, "--set", "simulation.t_final=10", "--engine", "general", "--out",
                             (tmp.path() / "general").string()});
  ASSERT_EQ(g.status, 0) << g.err;
  // `engine` names the run summary's schema; `run_engine` the fleet engine, when it ran.
  const std::string sa = slurp(tmp.path() / "auto" / "summary.json");
  const std::string sg = slurp(tmp.path() / "general" / "summary.json");
  EXPECT_TRUE(has(sa, "\"engine\": \"simulator\""));
  EXPECT_TRUE(has(sa, "\"run_engine\": \"fleet\""));
  EXPECT_TRUE(has(sa, "\"max_turn_per_interval\": "));
  EXPECT_TRUE(has(sg, "\"engine\": \"simulator\""));
  EXPECT_FALSE(has(sg, "run_engine"));
  EXPECT_TRUE(has(a.out, "engine: fleet"));
  EXPECT_FALSE(has(g.out, "engine: fleet"));
  const std::string ta = slurp(tmp.path() / "auto" / "trajectory.csv");
  const std::string tg = slurp(tmp.path() / "general" / "trajectory.csv");
  EXPECT_EQ(times_of(ta), times_of(tg));  // the same schedule, to the printed digit
  EXPECT_NE(ta, tg);                      // but another integrator
  EXPECT_EQ(times_of(slurp(tmp.path() / "auto" / "errors.csv")), times_of(slurp(tmp.path() / "general" / "errors.csv")));
}

TEST(RunEngineCli, AutoTakesTheGeneralSimulatorWhereTheFleetIsNotExact) {
  TempDir tmp;
  const ChildResult r = run_cotrack({"run", "--set", "controller.law=continuous", "--set", "simulation.t_final=2", "--out",
                             (tmp.path() / "out").string()});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_FALSE(has(slurp(tmp.path() / "out" / "summary.json"), "run_engine"));
}

TEST(RunEngineCli, FleetOnAScenarioItCannotRunExactlyIsOneLineNamingTheKey) {
  TempDir tmp;
  struct Case {
    std::vector<std::string> sets;
    std::string key;
  };
  const std::vector<Case> cases = {
      {{"controller.law=continuous"}, "controller.law"},
      {{"controller.law=kanayama"}, "controller.law"},
      {{"simulation.output_period=0.05"}, "simulation.output_period"},
      {{"controller.trigger={rule: threshold, c0: 0.01}"}, "controller.trigger"},
      {{"network.delay=0.01", "network.compensation=leader"}, "network.compensation"},
  };
  for (const Case& c : cases) {
    std::vector<std::string> args = {"run", "--engine", "fleet", "--out", (tmp.path() / "out").string()};
    for (const std::string& s : c.sets) args.insert(args.end(), {"--set", s});
    const ChildResult r = run_cotrack(args);
    EXPECT_EQ(r.status, 2) << c.key << ": " << r.err;
    const std::vector<std::string> lines = cotrack::testing::lines_of(r.err);
    ASSERT_EQ(lines.size(), 1u) << r.err;
    EXPECT_TRUE(has(lines[0], "<embedded paper scenario>: " + c.key + ": --engine fleet: ")) << lines[0];
    EXPECT_FALSE(fs::exists(tmp.path() / "out"));
  }
  const ChildResult bad = run_cotrack({"run", "--engine", "fast", "--out", (tmp.path() / "out").string()});
  EXPECT_EQ(bad.status, 2);
  EXPECT_TRUE(has(bad.err, "--engine: ")) << bad.err;
  EXPECT_TRUE(has(bad.err, "expected auto, general or fleet")) << bad.err;
  EXPECT_FALSE(fs::exists(tmp.path() / "out"));
}

TEST(RunEngineCli, ADivergingRunOnTheFleetEngineKeepsItsOutputsAndExitsOne) {
  TempDir tmp;
  const fs::path out = tmp.path() / "out";
  const ChildResult r = run_cotrack({"run", "--engine", "fleet", "--set", "controller.period=3", "--set",
                             "simulation.output_period=3", "--set", "simulation.t_final=600", "--out", out.string()});
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_TRUE(has(r.out, "DIVERGED at t = ")) << r.out;
  EXPECT_TRUE(has(r.out, "exceeded simulation.divergence_bound = 1000000 at t = ")) << r.out;
  const std::string summary = slurp(out / "summary.json");
  EXPECT_TRUE(has(summary, "\"diverged\": true"));
  EXPECT_TRUE(has(summary, "\"run_engine\": \"fleet\""));
  EXPECT_GT(cotrack::testing::lines_of(slurp(out / "trajectory.csv")).size(), 5u);
}

}  // namespace
