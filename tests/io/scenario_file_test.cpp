// Tests of the scenario loader on good input: the paper's scenario (Table I), the
// defaults of docs/scenario-format.md, and --set overrides.
// Bad input is in scenario_errors_test.cpp and override_errors_test.cpp.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "cotrack/embedded_scenarios.hpp"
#include "cotrack/io/scenario_file.hpp"
#include "io/scenario_test_support.hpp"
#include "support/source_files.hpp"

namespace cotrack {
namespace {

using test::dump;
using test::edit;
using test::kValid;

constexpr double pi = std::numbers::pi;
using cotrack::testing::kPaperYaml;

TEST(PaperScenario, HasTheLeaderOfSectionFour) {
  const Scenario s = load_scenario_file(kPaperYaml);
  EXPECT_EQ(s.name, "paper");
  EXPECT_EQ(s.source, kPaperYaml);
  EXPECT_EQ(s.leader.initial_pose().x, 0.0);
  EXPECT_EQ(s.leader.initial_pose().y, -6.25);
  EXPECT_EQ(s.leader.initial_pose().theta, 0.0);
  EXPECT_EQ(s.leader.v0(0.0), 4.0 + 1.0 / std::sqrt(200.0));
  EXPECT_EQ(s.leader.omega0(0.0), 0.8 - 1.0 / std::sqrt(800.0));
  EXPECT_DOUBLE_EQ(s.leader.v0(1.0), 4.0 + 1.0 / std::sqrt(300.0));
}

TEST(PaperScenario, HasTheRobotsOfTableOne) {
  const Scenario s = load_scenario_file(kPaperYaml);
  ASSERT_EQ(s.num_robots(), 4);
  struct Row { double x, y, theta, px, py; };
  const Row table[] = {{-0.33, -0.4, -pi / 6, -1, 0},
                       {0.92, 0.2, pi / 3, 0, 1},
                       {-0.15, 0.88, 2 * pi / 3, 1, 0},
                       {-1.18, 1, pi / 2, 0, -1}};
  for (int i = 0; i < 4; ++i) {
    SCOPED_TRACE("robot " + std::to_string(i + 1));
    const RobotSpec& r = s.robots[static_cast<std::size_t>(i)];
    EXPECT_EQ(r.id, i + 1);
    EXPECT_EQ(r.initial_pose.x, table[i].x);
    EXPECT_EQ(r.initial_pose.y, table[i].y);
    EXPECT_EQ(r.initial_pose.theta, table[i].theta);  // exact: -pi/6 is evaluated, not rounded
    EXPECT_EQ(r.offset.px, table[i].px);
    EXPECT_EQ(r.offset.py, table[i].py);
  }
}

TEST(PaperScenario, HasTheGraphControllerAndSimulation) {
  const Scenario s = load_scenario_file(kPaperYaml);
  const std::vector<std::pair<int, int>> expected = {{0, 1}, {1, 2}, {2, 3}, {3, 4}, {4, 1}, {1, 3}};
  ASSERT_EQ(s.graph.edges().size(), 6u);
  for (std::size_t k = 0; k < expected.size(); ++k) {
    EXPECT_EQ(s.graph.edges()[k].from, expected[k].first);
    EXPECT_EQ(s.graph.edges()[k].to, expected[k].second);
    EXPECT_EQ(s.graph.edges()[k].weight, 1.0);
  }
  EXPECT_EQ(s.graph.num_robots(), 4);
  EXPECT_EQ(s.graph.pinning_gain(1), 1.0);
  EXPECT_EQ(s.graph.pinning_gain(2), 0.0);
  EXPECT_EQ(s.controller.law, Law::sampled);
  EXPECT_EQ(s.controller.gains.kv, 1.0);
  EXPECT_EQ(s.controller.gains.komega, 0.5);
  EXPECT_EQ(s.controller.period_s, 0.04);
  EXPECT_EQ(s.simulation.t_final_s, 100.0);
  EXPECT_EQ(s.simulation.output_period_s, 0.04);
  EXPECT_EQ(s.simulation.abs_tolerance, 1e-12);
  EXPECT_EQ(s.simulation.rel_tolerance, 1e-12);
  EXPECT_FALSE(s.analysis.pe_window_s.has_value());
}

TEST(PaperScenario, EmbeddedCopyLoadsTheSame) {
  const Scenario from_file = load_scenario_file(kPaperYaml);
  const Scenario embedded =
      load_scenario_text(embedded::kPaperScenario, "<embedded paper scenario>");
  EXPECT_EQ(embedded.source, "<embedded paper scenario>");
  EXPECT_EQ(dump(embedded), dump(from_file));
}

// ---- good input and defaults ---------------------------------------------------------

TEST(ScenarioDefaults, ValidBaseLoads) {
  const Scenario s = load_scenario_text(kValid, "test.yaml");
  EXPECT_EQ(s.name, "test");
  EXPECT_EQ(s.num_robots(), 2);
  EXPECT_EQ(s.robots[1].offset.py, 1.0);
  EXPECT_EQ(s.leader.v0(0.0), 1.0);
  EXPECT_EQ(s.controller.period_s, 0.1);
}

TEST(ScenarioDefaults, OffsetDefaultsToZero) {
  const Scenario s = load_scenario_text(kValid, "test.yaml");
  EXPECT_EQ(s.robots[0].offset.px, 0.0);
  EXPECT_EQ(s.robots[0].offset.py, 0.0);
}

TEST(ScenarioDefaults, EdgeWeightDefaultsToOne) {
  const Scenario s = load_scenario_text(kValid, "test.yaml");
  ASSERT_EQ(s.graph.edges().size(), 2u);
  EXPECT_EQ(s.graph.edges()[0].weight, 1.0);  // written [0, 1]
  EXPECT_EQ(s.graph.edges()[1].weight, 2.0);  // written [1, 2, 2.0]
}

TEST(ScenarioDefaults, OutputPeriodDefaultsToControllerPeriod) {
  const Scenario s = load_scenario_text(kValid, "test.yaml");
  EXPECT_EQ(s.simulation.output_period_s, 0.1);
}

TEST(ScenarioDefaults, ContinuousLawNeedsNoPeriodAndOutputsEvery40ms) {
  const std::string yaml =
      edit(edit(kValid, "  law: sampled", "  law: continuous"), "  period: 0.1\n", "");
  const Scenario s = load_scenario_text(yaml, "test.yaml");
  EXPECT_EQ(s.controller.law, Law::continuous);
  EXPECT_EQ(s.simulation.output_period_s, 0.04);
}

TEST(ScenarioDefaults, TolerancesDefaultAndOverride) {
  EXPECT_EQ(load_scenario_text(kValid, "t").simulation.abs_tolerance, 1e-12);
  EXPECT_EQ(load_scenario_text(kValid, "t").simulation.rel_tolerance, 1e-12);
  const std::string yaml = edit(kValid, "  t_final: 10", "  t_final: 10\n  tolerances: {rel: 1e-9}");
  const Scenario s = load_scenario_text(yaml, "t");
  EXPECT_EQ(s.simulation.abs_tolerance, 1e-12);
  EXPECT_EQ(s.simulation.rel_tolerance, 1e-9);
}

TEST(ScenarioDefaults, NaiveHoldLawAndPeWindow) {
  const std::string yaml = edit(kValid, "  law: sampled", "  law: naive-hold") +
                           "analysis: {pe_window: 2*pi}\n";
  const Scenario s = load_scenario_text(yaml, "t");
  EXPECT_EQ(s.controller.law, Law::naive_hold);
  ASSERT_TRUE(s.analysis.pe_window_s.has_value());
  EXPECT_EQ(*s.analysis.pe_window_s, 2 * pi);
}

TEST(ScenarioDefaults, EmptyOptionalSectionIsAccepted) {
  const Scenario s = load_scenario_text(kValid + "analysis:\n", "t");
  EXPECT_FALSE(s.analysis.pe_window_s.has_value());
}

TEST(ScenarioNumbers, ConstantExpressionsAndPlainNumbers) {
  std::string yaml = edit(kValid, "[1, 0, 0]", "[2*sqrt(2), 1e-3, -pi/6]");
  yaml = edit(yaml, "  v: \"1 + 0.1*sin(t)\"", "  v: 3");
  const Scenario s = load_scenario_text(yaml, "t");
  EXPECT_EQ(s.robots[0].initial_pose.x, 2 * std::sqrt(2.0));
  EXPECT_EQ(s.robots[0].initial_pose.y, 1e-3);
  EXPECT_EQ(s.robots[0].initial_pose.theta, -pi / 6);
  EXPECT_EQ(s.leader.v0(0.0), 3.0);  // a plain number is a constant function of t
  EXPECT_EQ(s.leader.v0(7.0), 3.0);
}

TEST(ScenarioNumbers, LeaderSpeedIsAFunctionOfTime) {
  const Scenario s = load_scenario_text(kValid, "t");
  EXPECT_EQ(s.leader.v0(2.0), 1 + 0.1 * std::sin(2.0));
}

TEST(ScenarioRobots, AnyOrderIsStoredById) {
  const std::string yaml = edit(kValid,
                                "  - {id: 1, pose: [1, 0, 0]}\n  - {id: 2, pose: [0, 1, 0], offset: [0, 1]}",
                                "  - {id: 2, pose: [0, 1, 0], offset: [0, 1]}\n  - {id: 1, pose: [1, 0, 0]}");
  const Scenario s = load_scenario_text(yaml, "t");
  EXPECT_EQ(s.robots[0].id, 1);
  EXPECT_EQ(s.robots[0].initial_pose.x, 1.0);
  EXPECT_EQ(s.robots[1].id, 2);
  EXPECT_EQ(s.robots[1].offset.py, 1.0);
}

TEST(ScenarioFile, FixtureFileLoadsAndNamesItself) {
  const std::string path = COTRACK_SOURCE_DIR "/tests/io/data/valid.yaml";
  const Scenario s = load_scenario_file(path);
  EXPECT_EQ(s.source, path);
  EXPECT_EQ(s.name, "fixture");
}

TEST(SchemaKeys, ListsEveryKeyOnce) {
  const auto& keys = scenario_schema_keys();
  EXPECT_NE(std::find(keys.begin(), keys.end(), "simulation.tolerances.rel"), keys.end());
  EXPECT_NE(std::find(keys.begin(), keys.end(), "robots[].pose"), keys.end());
  for (std::size_t i = 0; i < keys.size(); ++i)
    for (std::size_t j = i + 1; j < keys.size(); ++j) EXPECT_NE(keys[i], keys[j]);
}

// ---- overrides ------------------------------------------------------------------------
// Each override must give exactly what the same edit of the file gives, and differ from
// the unmodified file: it changed its key and nothing else.

void expect_same_as_edit(const std::vector<std::string>& overrides, const std::string& edited) {
  const Scenario base = load_scenario_text(kValid, "t");
  const Scenario overridden = load_scenario_text(kValid, "t", overrides);
  const Scenario expected = load_scenario_text(edited, "t");
  EXPECT_EQ(dump(overridden), dump(expected));
  EXPECT_NE(dump(overridden), dump(base));
}

TEST(ScenarioOverrides, LawToContinuous) {
  expect_same_as_edit({"controller.law=continuous"},
                      edit(kValid, "  law: sampled", "  law: continuous"));
}

TEST(ScenarioOverrides, Period) {
  expect_same_as_edit({"controller.period=0.05"}, edit(kValid, "  period: 0.1", "  period: 0.05"));
  EXPECT_EQ(load_scenario_text(kValid, "t", {"controller.period=0.05"}).controller.period_s, 0.05);
}

TEST(ScenarioOverrides, OmegaExpressionWithAndWithoutQuotes) {
  const std::string edited = edit(kValid, "  omega: \"0.5\"", "  omega: 0.8+0.4*sin(t)");
  expect_same_as_edit({"leader.omega=0.8+0.4*sin(t)"}, edited);
  expect_same_as_edit({"leader.omega=\"0.8+0.4*sin(t)\""}, edited);
  EXPECT_EQ(load_scenario_text(kValid, "t", {"leader.omega=0.8+0.4*sin(t)"}).leader.omega0(1.0),
            0.8 + 0.4 * std::sin(1.0));
}

TEST(ScenarioOverrides, RobotPoseByListPosition) {
  expect_same_as_edit({"robots[0].pose=[0,0,-pi/6]"},
                      edit(kValid, "{id: 1, pose: [1, 0, 0]}", "{id: 1, pose: [0, 0, -pi/6]}"));
}

TEST(ScenarioOverrides, OneElementOfAPose) {
  expect_same_as_edit({"leader.pose[2]=pi"}, edit(kValid, "  pose: [0, 0, 0]", "  pose: [0, 0, pi]"));
}

TEST(ScenarioOverrides, AnEdge) {
  expect_same_as_edit({"graph.edges[1]=[0,2,0.5]"}, edit(kValid, "[1, 2, 2.0]", "[0, 2, 0.5]"));
}

TEST(ScenarioOverrides, AKeyAbsentFromTheFile) {
  expect_same_as_edit({"simulation.output_period=0.2"},
                      edit(kValid, "  t_final: 10", "  t_final: 10\n  output_period: 0.2"));
}

TEST(ScenarioOverrides, CreatesMissingOptionalSections) {
  expect_same_as_edit({"simulation.tolerances.abs=1e-9", "analysis.pe_window=5"},
                      edit(kValid, "  t_final: 10", "  t_final: 10\n  tolerances: {abs: 1e-9}") +
                          "analysis: {pe_window: 5}\n");
}

TEST(ScenarioOverrides, LaterOverrideWins) {
  const Scenario s =
      load_scenario_text(kValid, "t", {"controller.kv=2", "controller.kv=3"});
  EXPECT_EQ(s.controller.gains.kv, 3.0);
}

TEST(ScenarioOverrides, WholeSection) {
  const Scenario s = load_scenario_text(
      kValid, "t", {"controller={law: continuous, kv: 2, komega: 3}"});
  EXPECT_EQ(s.controller.law, Law::continuous);
  EXPECT_EQ(s.controller.gains.kv, 2.0);
  EXPECT_EQ(s.controller.gains.komega, 3.0);
}

TEST(ScenarioOverrides, ApplyToFilesToo) {
  const Scenario s = load_scenario_file(kPaperYaml, {"controller.law=continuous"});
  EXPECT_EQ(s.controller.law, Law::continuous);
  EXPECT_EQ(s.controller.period_s, 0.04);
  EXPECT_EQ(s.robots[2].initial_pose.theta, 2 * pi / 3);
}

}  // namespace
}  // namespace cotrack
