// `cotrack fleet` end to end: the same bits on any thread count, the core's answer on the
// paper's robots, the recorded robots only, bad input.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cli/cli_support.hpp"
#include "support/text_files.hpp"

namespace {

namespace fs = std::filesystem;
using cotrack::testing::lines_of;
using cotrack::testing::run_command;
using cotrack::testing::slurp;
using cotrack::testing::TempDir;

nlohmann::json summary(const fs::path& dir) { return nlohmann::json::parse(slurp(dir / "summary.json")); }

TEST(FleetCli, OneAndTwoThreadsWriteTheSameRecordAndSummary) {
  TempDir tmp;
  const std::string base = "fleet --robots 5000 --seed 4 --record 0,1,4999 --set simulation.t_final=2 ";
  const auto one = run_command(base + "--threads 1 --out " + (tmp.path() / "one").string());
  const auto two = run_command(base + "--threads 2 --out " + (tmp.path() / "two").string());
  ASSERT_EQ(one.status, 0) << one.output;
  ASSERT_EQ(two.status, 0) << two.output;
  const std::string rec = slurp(tmp.path() / "one" / "record.csv");
  EXPECT_EQ(rec, slurp(tmp.path() / "two" / "record.csv"));
  const auto lines = lines_of(rec);
  EXPECT_EQ(lines.size(), 1 + 3 * 51u);  // header + 3 robots at t_0..t_50
  EXPECT_EQ(lines[0], "t,robot,x,y,theta");
  EXPECT_EQ(lines[1], "0,0,0,-6.25,0");  // the paper's leader at t = 0
  const auto s1 = summary(tmp.path() / "one"), s2 = summary(tmp.path() / "two");
  EXPECT_EQ(s1["engine"], "fleet");
  EXPECT_EQ(s1["num_robots"], 5000);
  EXPECT_EQ(s1["edges"], 15000);
  EXPECT_EQ(s1["intervals"], 50);
  EXPECT_EQ(s1["final_max_error"].get<double>(), s2["final_max_error"].get<double>());
  EXPECT_EQ(s1["peak_max_error"].get<double>(), s2["peak_max_error"].get<double>());
  EXPECT_FALSE(s1["diverged"].get<bool>());
}

TEST(FleetCli, ThePapersRobotsEndWhereTheCoreRunEnds) {
  TempDir tmp;
  const auto f = run_command("fleet --out " + (tmp.path() / "f").string());
  const auto r = run_command("run --out " + (tmp.path() / "r").string());
  ASSERT_EQ(f.status, 0) << f.output;
  ASSERT_EQ(r.status, 0) << r.output;
  const double ef = summary(tmp.path() / "f")["final_max_error"].get<double>();
  const double er = summary(tmp.path() / "r")["final_max_error"].get<double>();
  EXPECT_NEAR(ef, er, 1e-11);  // both ~1.08e-5: the engine and the core agree to rounding
  EXPECT_NEAR(summary(tmp.path() / "f")["settling_time_s"].get<double>(),
              summary(tmp.path() / "r")["settling_time_s"].get<double>(), 1e-9);
  EXPECT_FALSE(fs::exists(tmp.path() / "f" / "record.csv"));  // nothing asked for, nothing written
}

TEST(FleetCli, RunAndFleetWriteOneSummarySchema) {
  // The keys of docs/outputs.md's common table, in the same order, with the same values
  // where they describe the same thing.
  TempDir tmp;
  ASSERT_EQ(run_command("fleet --out " + (tmp.path() / "f").string()).status, 0);
  ASSERT_EQ(run_command("run --out " + (tmp.path() / "r").string()).status, 0);
  const auto f = nlohmann::ordered_json::parse(slurp(tmp.path() / "f" / "summary.json"));
  const auto r = nlohmann::ordered_json::parse(slurp(tmp.path() / "r" / "summary.json"));
  const std::vector<std::string> common{
      "engine", "scenario", "source", "law", "kv", "komega", "period_s", "t_final_s", "num_robots",
      "final_max_error", "peak_max_error", "settling_threshold", "settling_time_s", "decay_rate_per_s",
      "diverged"};
  for (const auto* s : {&f, &r}) {
    std::vector<std::string> first;
    for (const auto& [key, value] : s->items()) first.push_back(key);
    first.resize(std::min(first.size(), common.size()));
    EXPECT_EQ(first, common);
  }
  EXPECT_EQ(f["engine"], "fleet");
  EXPECT_EQ(r["engine"], "simulator");
  for (const char* same : {"scenario", "source", "law", "kv", "komega", "period_s", "t_final_s", "num_robots",
                           "settling_threshold", "diverged"})
    EXPECT_EQ(f[same], r[same]) << same;
  EXPECT_FALSE(f.contains("final_errors"));  // per robot: only a run's summary, a fleet may be 10^6
}

TEST(FleetCli, BadInputIsOneLineExitTwoAndNoOutput) {
  TempDir tmp;
  const fs::path out = tmp.path() / "o";
  struct Case {
    std::string args, names;
  } cases[] = {
      {"fleet --record 0,9", "--record"},
      {"fleet --record 1,x", "--record"},
      {"fleet --set controller.law=continuous", "controller.law"},
      {"fleet --robots 100 --graph random:0", "--graph"},
      {"fleet --robots 100 --initial disc:3", "--initial"},
  };
  for (const Case& c : cases) {
    const auto r = run_command(c.args + " --out " + out.string());
    EXPECT_EQ(r.status, 2) << c.args << "\n" << r.output;
    EXPECT_NE(r.output.find(c.names), std::string::npos) << c.args << "\n" << r.output;
    EXPECT_EQ(lines_of(r.output).size(), 1u) << c.args << "\n" << r.output;
    EXPECT_FALSE(fs::exists(out)) << c.args;
  }
}

}  // namespace
