// The runs `cotrack view` finds in the folders given, and the scenario.yaml every run
// folder now carries: the scenario as it ran, --set overrides applied.

#include "cotrack/view/run_catalog.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "cli/cli_support.hpp"
#include "cotrack/error.hpp"
#include "cotrack/io/scenario_file.hpp"
#include "support/text_files.hpp"

namespace cotrack::view {
namespace {

namespace fs = std::filesystem;
using cotrack::testing::run_command;
using cotrack::testing::TempDir;
using cotrack::testing::write_text;


TEST(RunCatalog, KindsFromTheFilesEachCommandWrites) {
  TempDir tmp;
  const fs::path a = tmp.path() / "a", b = tmp.path() / "b", c = tmp.path() / "c", d = tmp.path() / "d";
  for (const fs::path& p : {a, b, c, d}) fs::create_directories(p);
  write_text(a / "trajectory.csv", "t,robot,x,y,theta,v,omega\n");
  write_text(b / "trajectory.csv", "t,robot,x,y,theta,v,omega\n");
  write_text(b / "summary.json", R"({"engine": "network"})");
  write_text(c / "summary.json", R"({"engine": "fleet"})");
  write_text(d / "compare.csv", "law\n");
  write_text(d / "curves.csv", "law,run,t,error,error_mod2pi\n");
  write_text(tmp.path() / "sweep.csv", "run,seed,final_error\n");
  const std::vector<ViewRun> runs = catalog_runs({a, b, c, d, tmp.path() / "sweep.csv"});
  ASSERT_EQ(runs.size(), 5u);
  EXPECT_EQ(runs[0].kind, "run");
  EXPECT_EQ(runs[1].kind, "launch");
  EXPECT_EQ(runs[2].kind, "fleet");
  EXPECT_EQ(runs[3].kind, "compare");
  EXPECT_EQ(runs[4].kind, "sweep");
  EXPECT_EQ(runs[4].label, "sweep.csv");
  for (std::size_t i = 0; i < runs.size(); ++i) EXPECT_EQ(runs[i].id, std::to_string(i));
  // No scenario.yaml: a note, not an error.
  EXPECT_TRUE(runs[0].meta["scenario"].is_null());
  EXPECT_EQ(runs[0].meta["notes"].size(), 1u);
}

TEST(RunCatalog, TwoFoldersOfOneNameGetTheirParentsInTheLabel) {
  TempDir tmp;
  for (const char* p : {"x/out", "y/out"}) {
    fs::create_directories(tmp.path() / p);
    write_text(tmp.path() / p / "trajectory.csv", "t,robot,x,y,theta,v,omega\n");
  }
  const std::vector<ViewRun> runs = catalog_runs({tmp.path() / "x/out", tmp.path() / "y/out/"});
  EXPECT_EQ(runs[0].label, "x/out");
  EXPECT_EQ(runs[1].label, "y/out");
}

TEST(RunCatalog, BadPathsAreInputErrorsNamingThem) {
  TempDir tmp;
  fs::create_directories(tmp.path() / "empty");
  write_text(tmp.path() / "notes.txt", "x");
  for (const fs::path& p : {tmp.path() / "missing", tmp.path() / "empty", tmp.path() / "notes.txt"}) {
    try {
      (void)catalog_runs({p});
      ADD_FAILURE() << p;
    } catch (const InputError& e) {
      EXPECT_EQ(e.where().file, p.string());
      EXPECT_EQ(e.where().key, "DIR");
    }
  }
}

TEST(RunCatalog, AScenarioYamlThatDoesNotLoadIsANote) {
  TempDir tmp;
  write_text(tmp.path() / "trajectory.csv", "t,robot,x,y,theta,v,omega\n");
  write_text(tmp.path() / "scenario.yaml", "robots: [\n");
  const std::vector<ViewRun> runs = catalog_runs({tmp.path()});
  EXPECT_TRUE(runs[0].meta["scenario"].is_null());
  ASSERT_EQ(runs[0].meta["notes"].size(), 1u);
  EXPECT_NE(runs[0].meta["notes"][0].get<std::string>().find("scenario.yaml"), std::string::npos);
}

// What run and fleet write: their scenario.yaml loads into the scenario they ran, overrides
// included, and the catalog finds analyze's JSON next to it.
TEST(ScenarioYaml, RunAndFleetWriteTheScenarioAsItRan) {
  TempDir tmp;
  const fs::path run = tmp.path() / "run", fleet = tmp.path() / "fleet";
  const auto r = run_command("run --set simulation.t_final=2 --set controller.period=0.05 --set "
                             "simulation.output_period=0.05 --out " + run.string());
  ASSERT_EQ(r.status, 0) << r.output;
  const Scenario ran = load_scenario_file((run / "scenario.yaml").string());
  EXPECT_EQ(ran.controller.period_s, 0.05);
  EXPECT_EQ(ran.simulation.t_final_s, 2.0);
  const Scenario paper = load_scenario_file(COTRACK_SOURCE_DIR "/scenarios/paper.yaml");
  ASSERT_EQ(ran.robots.size(), paper.robots.size());
  for (std::size_t i = 0; i < ran.robots.size(); ++i) {
    EXPECT_EQ(ran.robots[i].offset.px, paper.robots[i].offset.px);
    EXPECT_EQ(ran.robots[i].initial_pose.theta, paper.robots[i].initial_pose.theta);
  }
  EXPECT_EQ(ran.graph.edges().size(), paper.graph.edges().size());

  const auto f = run_command("fleet --robots 50 --record 0,1,2 --set simulation.t_final=1 --out " + fleet.string());
  ASSERT_EQ(f.status, 0) << f.output;
  EXPECT_EQ(load_scenario_file((fleet / "scenario.yaml").string()).simulation.t_final_s, 1.0);

  const auto a = run_command("analyze --set controller.period=0.05 --no-empirical --json " +
                             (run / "analysis.json").string());
  ASSERT_EQ(a.status, 0) << a.output;
  const std::vector<ViewRun> runs = catalog_runs({run, fleet});
  EXPECT_EQ(runs[0].kind, "run");
  EXPECT_EQ(runs[0].meta["analysis_file"], "analysis.json");
  EXPECT_TRUE(runs[0].meta["analysis"].contains("assumptions"));
  EXPECT_EQ(runs[0].meta["scenario"]["period_s"].get<double>(), 0.05);
  EXPECT_EQ(runs[1].kind, "fleet");
  EXPECT_TRUE(runs[1].meta["analysis"].is_null());
}

TEST(ScenarioYaml, AFailedRunLeavesNoScenarioYamlBehind) {
  TempDir tmp;
  const fs::path out = tmp.path() / "out";
  const auto r = run_command("run --set controller.period=-1 --out " + out.string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_FALSE(fs::exists(out));
  for (const fs::directory_entry& e : fs::directory_iterator(tmp.path())) ADD_FAILURE() << "left " << e.path();
}

}  // namespace
}  // namespace cotrack::view
