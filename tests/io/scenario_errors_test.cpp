// Bad scenario files: each must be an InputError naming file, 1-based line, dotted key
// and what was expected. The base text is test::kValid (line numbers in its comments);
// each test edits one thing.

#include <gtest/gtest.h>

#include <cstdint>
#include <fstream>
#include <sstream>
#include <string>

#include "cotrack/io/scenario_file.hpp"
#include "io/scenario_test_support.hpp"

namespace cotrack {
namespace {

using test::edit;
using test::error_of;
using test::fails_at;
using test::kValid;
using test::located;

const std::string kData = COTRACK_SOURCE_DIR "/tests/io/data/";

// ---- the file and its syntax ---------------------------------------------------------

TEST(ScenarioSyntax, MalformedYamlNamesItsLine) {
  EXPECT_TRUE(fails_at(edit(kValid, "  kv: 1\n", "  kv: 1: 2\n"), 15, "", "malformed YAML"));
}

TEST(ScenarioSyntax, TabIndentation) {
  EXPECT_TRUE(fails_at(edit(kValid, "  kv: 1\n", "\tkv: 1\n"), 15, "", "tab"));
}

TEST(ScenarioSyntax, MalformedFixtureFile) {
  const std::string path = kData + "malformed.yaml";
  try {
    load_scenario_file(path);
    ADD_FAILURE() << "loaded";
  } catch (const InputError& e) {
    EXPECT_TRUE(located(e, path, 5, "", "malformed YAML"));
  }
}

TEST(ScenarioSyntax, FileThatCannotBeOpened) {
  const std::string path = "/nonexistent-cotrack-dir/scenario.yaml";
  try {
    load_scenario_file(path);
    ADD_FAILURE() << "loaded";
  } catch (const InputError& e) {
    EXPECT_TRUE(located(e, path, 0, "", "cannot open the scenario file: No such file"));
  }
}

TEST(ScenarioSyntax, DirectoryIsNotAScenarioFile) {
  const std::string path = COTRACK_SOURCE_DIR "/scenarios";
  try {
    load_scenario_file(path);
    ADD_FAILURE() << "loaded";
  } catch (const InputError& e) {
    EXPECT_TRUE(located(e, path, 0, "", "is a directory"));
  }
}

TEST(ScenarioSyntax, EmptyText) {
  EXPECT_TRUE(fails_at("", 0, "", "the scenario is empty; expected a scenario: a map with keys name"));
}

TEST(ScenarioSyntax, OnlyComments) {
  EXPECT_TRUE(fails_at("# nothing here\n", 0, "", "the scenario is empty"));
}

TEST(ScenarioSyntax, TwoDocuments) {
  EXPECT_TRUE(fails_at(kValid + "---\nname: second\n", 20, "", "expected one YAML document"));
}

TEST(ScenarioSyntax, StrayCommaBeforeTheDocument) {
  // yaml-cpp 0.7's LoadAll loops on this until memory runs out; the loader must not.
  EXPECT_TRUE(fails_at("# a comment\n,\n" + kValid, 2, "", "malformed YAML: unexpected character ','"));
}

TEST(ScenarioSyntax, DocumentIsAList) {
  EXPECT_TRUE(fails_at("- 1\n- 2\n", 1, "", "expected a map with keys name, leader, robots"));
}

TEST(ScenarioSyntax, SourceNameIsTheFileOfTheError) {
  const InputError e = error_of("- 1\n", {}, "<embedded paper scenario>");
  EXPECT_EQ(e.where().file, "<embedded paper scenario>");
  EXPECT_EQ(std::string(e.what()), "<embedded paper scenario>:1: expected a map with keys name, "
                                   "leader, robots, graph, controller, simulation, analysis, seed, "
                                   "network, sensing, clocks, runtime, drive, safety, arena, got a "
                                   "list of 1 item");
}

// ---- unknown keys, at every level ---------------------------------------------------------

TEST(ScenarioUnknownKeys, TopLevelWithSuggestion) {
  EXPECT_TRUE(fails_at(kValid + "robot: 1\n", 20, "robot",
                       "unknown key 'robot' (did you mean 'robots'?); expected one of name, leader"));
}

TEST(ScenarioUnknownKeys, InLeader) {
  EXPECT_TRUE(fails_at(edit(kValid, "  omega: \"0.5\"\n", "  omgea: \"0.5\"\n"), 5, "leader.omgea",
                       "unknown key 'omgea' (did you mean 'omega'?); expected one of pose, v, omega"));
}

TEST(ScenarioUnknownKeys, InARobot) {
  EXPECT_TRUE(fails_at(edit(kValid, "[1, 0, 0]}", "[1, 0, 0], ofset: [0, 0]}"), 7,
                       "robots[0].ofset", "(did you mean 'offset'?)"));
}

TEST(ScenarioUnknownKeys, InGraph) {
  EXPECT_TRUE(fails_at(edit(kValid, "graph:\n", "graph:\n  nodes: 3\n"), 10, "graph.nodes",
                       "unknown key 'nodes'; expected one of edges"));
}

TEST(ScenarioUnknownKeys, InControllerIsReportedBeforeTheMissingKey) {
  // 'perod' also leaves 'period' missing: the typo is what the user needs to hear.
  EXPECT_TRUE(fails_at(edit(kValid, "  period: 0.1", "  perod: 0.1"), 17, "controller.perod",
                       "unknown key 'perod' (did you mean 'period'?)"));
}

TEST(ScenarioUnknownKeys, InSimulation) {
  EXPECT_TRUE(fails_at(kValid + "  dt: 0.1\n", 20, "simulation.dt",
                       "expected one of t_final, output_period, tolerances"));
}

TEST(ScenarioUnknownKeys, InTolerances) {
  EXPECT_TRUE(fails_at(kValid + "  tolerances: {abs: 1e-9, relative: 1e-9}\n", 20,
                       "simulation.tolerances.relative", "expected one of abs, rel"));
}

TEST(ScenarioUnknownKeys, InAnalysis) {
  EXPECT_TRUE(fails_at(kValid + "analysis:\n  pe_windw: 3\n", 21, "analysis.pe_windw",
                       "(did you mean 'pe_window'?)"));
}

TEST(ScenarioUnknownKeys, FixtureFileAtDepthThree) {
  const std::string path = kData + "unknown-key.yaml";
  try {
    load_scenario_file(path);
    ADD_FAILURE() << "loaded";
  } catch (const InputError& e) {
    EXPECT_TRUE(located(e, path, 9, "simulation.tolerances.absolute", "unknown key 'absolute'"));
  }
}

TEST(ScenarioUnknownKeys, DuplicateKey) {
  EXPECT_TRUE(fails_at(edit(kValid, "  kv: 1\n", "  kv: 1\n  kv: 2\n"), 16, "controller.kv",
                       "duplicate key 'kv' (first on line 15)"));
}

// ---- wrong types ------------------------------------------------------------------------

TEST(ScenarioTypes, TextWhereANumberIsExpected) {
  EXPECT_TRUE(fails_at(edit(kValid, "  kv: 1\n", "  kv: fast\n"), 15, "controller.kv",
                       "'fast' is not a number or a constant expression"));
}

TEST(ScenarioTypes, MapWhereAListIsExpected) {
  const std::string yaml =
      edit(kValid, "  - {id: 1, pose: [1, 0, 0]}\n  - {id: 2, pose: [0, 1, 0], offset: [0, 1]}\n",
           "  id: 1\n  pose: [1, 0, 0]\n");
  EXPECT_TRUE(fails_at(yaml, 7, "robots", "expected a list of robots, each {id, pose, offset}, got a map"));
}

TEST(ScenarioTypes, ListWhereAMapIsExpected) {
  const std::string yaml = edit(kValid, "controller:\n  law: sampled\n  kv: 1\n  komega: 0.5\n  period: 0.1\n",
                                "controller: [sampled, 1, 0.5, 0.1]\n");
  EXPECT_TRUE(fails_at(yaml, 13, "controller",
                       "expected a map with keys law, kv, komega, period, kx, ky, ktheta, trigger, got a list of 4 items"));
}

TEST(ScenarioTypes, PoseOfLengthTwo) {
  EXPECT_TRUE(fails_at(edit(kValid, "[0, 1, 0], offset", "[0, 1], offset"), 8, "robots[1].pose",
                       "expected a list of 3 numbers [x, y, theta], got a list of 2 items"));
}

TEST(ScenarioTypes, PoseOfLengthFour) {
  EXPECT_TRUE(fails_at(edit(kValid, "  pose: [0, 0, 0]", "  pose: [0, 0, 0, 0]"), 3, "leader.pose",
                       "expected a list of 3 numbers [x, y, theta], got a list of 4 items"));
}

TEST(ScenarioTypes, PoseIsANumber) {
  EXPECT_TRUE(fails_at(edit(kValid, "  pose: [0, 0, 0]", "  pose: 0"), 3, "leader.pose",
                       "expected a list of 3 numbers [x, y, theta], got '0'"));
}

TEST(ScenarioTypes, PoseElementIsText) {
  EXPECT_TRUE(fails_at(edit(kValid, "[1, 0, 0]", "[1, zero, 0]"), 7, "robots[0].pose[1]",
                       "'zero' is not a number"));
}

TEST(ScenarioTypes, OffsetOfLengthThree) {
  EXPECT_TRUE(fails_at(edit(kValid, "offset: [0, 1]", "offset: [0, 1, 2]"), 8, "robots[1].offset",
                       "expected a list of 2 numbers [px, py]"));
}

TEST(ScenarioTypes, NameIsAList) {
  EXPECT_TRUE(fails_at(edit(kValid, "name: test", "name: [a, b]"), 1, "name",
                       "expected a non-empty text, got a list of 2 items"));
}

TEST(ScenarioTypes, NameThatIsNotAFolderName) {
  // The name becomes the output folder cotrack-out/<name>: it must not leave that folder.
  EXPECT_TRUE(fails_at(edit(kValid, "name: test", "name: ../../etc"), 1, "name",
                       "expected a name usable as a folder name"));
  EXPECT_TRUE(fails_at(edit(kValid, "name: test", "name: \"..\""), 1, "name", "folder name"));
}

TEST(ScenarioTypes, RobotIdIsNotAnInteger) {
  EXPECT_TRUE(fails_at(edit(kValid, "{id: 1,", "{id: 1.5,"), 7, "robots[0].id",
                       "expected a robot id (an integer), got '1.5'"));
}

TEST(ScenarioTypes, RobotIsNotAMap) {
  EXPECT_TRUE(fails_at(edit(kValid, "  - {id: 1, pose: [1, 0, 0]}", "  - [1, 1, 0, 0]"), 7,
                       "robots[0]", "expected a map with keys id, pose, offset"));
}

TEST(ScenarioTypes, EdgesIsAMap) {
  EXPECT_TRUE(fails_at(edit(kValid, "  edges:\n    - [0, 1]\n    - [1, 2, 2.0]\n",
                            "  edges: {from: 0, to: 1}\n"),
                       10, "graph.edges", "expected a list of edges [from, to, weight], got a map"));
}

TEST(ScenarioTypes, EdgeOfLengthFour) {
  EXPECT_TRUE(fails_at(edit(kValid, "    - [0, 1]\n", "    - [0, 1, 1, 1]\n"), 11, "graph.edges[0]",
                       "expected an edge [from, to] or [from, to, weight], got a list of 4 items"));
}

TEST(ScenarioTypes, EdgeIsANumber) {
  EXPECT_TRUE(fails_at(edit(kValid, "    - [0, 1]\n", "    - 1\n"), 11, "graph.edges[0]",
                       "expected an edge [from, to] or [from, to, weight], got '1'"));
}

TEST(ScenarioTypes, EdgeNodeIsText) {
  EXPECT_TRUE(fails_at(edit(kValid, "- [0, 1]", "- [0, one]"), 11, "graph.edges[0]",
                       "expected the edge's 'to' node (an integer), got 'one'"));
}

TEST(ScenarioTypes, ExpressionIsAList) {
  EXPECT_TRUE(fails_at(edit(kValid, "  v: \"1 + 0.1*sin(t)\"", "  v: [1, 2]"), 4, "leader.v",
                       "expected an expression of t"));
}

TEST(ScenarioTypes, EmptyValueIsReportedOnItsOwnLine) {
  // yaml-cpp marks an empty value at the next token (line 16); the key is on line 15.
  EXPECT_TRUE(fails_at(edit(kValid, "  kv: 1\n", "  kv:\n"), 15, "controller.kv",
                       "expected a number, got nothing (null)"));
}

TEST(ScenarioTypes, LawIsAList) {
  EXPECT_TRUE(fails_at(edit(kValid, "  law: sampled", "  law: [sampled]"), 14, "controller.law",
                       "expected a non-empty text"));
}

// ---- missing required fields ----------------------------------------------------------------

TEST(ScenarioMissing, Section) {
  EXPECT_TRUE(fails_at(edit(kValid, "simulation:\n  t_final: 10\n", ""), 1, "simulation",
                       "missing required key 'simulation'; expected a map with t_final"));
}

TEST(ScenarioMissing, SectionIsReportedBeforeBadContentsOfOthers) {
  std::string yaml = edit(kValid, "controller:\n  law: sampled\n  kv: 1\n  komega: 0.5\n  period: 0.1\n", "");
  yaml = edit(yaml, "[1, 0, 0]", "[1, 0]");
  EXPECT_TRUE(fails_at(yaml, 1, "controller", "missing required key 'controller'"));
}

TEST(ScenarioMissing, Name) {
  EXPECT_TRUE(fails_at(edit(kValid, "name: test\n", ""), 1, "name", "missing required key 'name'"));
}

TEST(ScenarioMissing, LeaderOmega) {
  EXPECT_TRUE(fails_at(edit(kValid, "  omega: \"0.5\"\n", ""), 3, "leader.omega",
                       "missing required key 'omega'; expected the leader's turn rate"));
}

TEST(ScenarioMissing, RobotPose) {
  EXPECT_TRUE(fails_at(edit(kValid, "{id: 2, pose: [0, 1, 0], offset", "{id: 2, offset"), 8,
                       "robots[1].pose", "missing required key 'pose'"));
}

TEST(ScenarioMissing, RobotId) {
  EXPECT_TRUE(fails_at(edit(kValid, "{id: 1, pose", "{pose"), 7, "robots[0].id",
                       "missing required key 'id'; expected the robot's id, an integer 1..2"));
}

TEST(ScenarioMissing, GraphEdges) {
  EXPECT_TRUE(fails_at(edit(kValid, "graph:\n  edges:\n    - [0, 1]\n    - [1, 2, 2.0]\n", "graph: {}\n"),
                       9, "graph.edges", "missing required key 'edges'"));
}

TEST(ScenarioMissing, Law) {
  EXPECT_TRUE(fails_at(edit(kValid, "  law: sampled\n", ""), 14, "controller.law",
                       "missing required key 'law'; expected continuous, sampled, naive-hold or kanayama"));
}

TEST(ScenarioMissing, Komega) {
  EXPECT_TRUE(fails_at(edit(kValid, "  komega: 0.5\n", ""), 14, "controller.komega",
                       "missing required key 'komega'"));
}

TEST(ScenarioMissing, PeriodOfTheSampledLaw) {
  EXPECT_TRUE(fails_at(edit(kValid, "  period: 0.1\n", ""), 14, "controller.period",
                       "the sampling period T0 > 0 in seconds (the sampled law samples)"));
}

TEST(ScenarioMissing, PeriodOfTheNaiveHold) {
  const std::string yaml = edit(edit(kValid, "  period: 0.1\n", ""), "law: sampled", "law: naive-hold");
  EXPECT_TRUE(fails_at(yaml, 14, "controller.period", "(the naive-hold law samples)"));
}

TEST(ScenarioMissing, TFinal) {
  EXPECT_TRUE(fails_at(edit(kValid, "  t_final: 10\n", "  output_period: 0.1\n"), 19,
                       "simulation.t_final", "missing required key 't_final'"));
}

// ---- values out of range ------------------------------------------------------------------

TEST(ScenarioRanges, KvZero) {
  EXPECT_TRUE(fails_at(edit(kValid, "  kv: 1\n", "  kv: 0\n"), 15, "controller.kv",
                       "expected a gain k_v > 0, got 0"));
}

TEST(ScenarioRanges, KomegaNegative) {
  EXPECT_TRUE(fails_at(edit(kValid, "  komega: 0.5", "  komega: -0.5"), 16, "controller.komega",
                       "expected a gain k_omega > 0, got -0.5"));
}

TEST(ScenarioRanges, PeriodZero) {
  EXPECT_TRUE(fails_at(edit(kValid, "  period: 0.1", "  period: 0"), 17, "controller.period",
                       "expected a sampling period T0 (seconds) > 0, got 0"));
}

TEST(ScenarioRanges, PeriodNegativeExpressionShowsItsValue) {
  EXPECT_TRUE(fails_at(edit(kValid, "  period: 0.1", "  period: -pi/100"), 17, "controller.period",
                       "got '-pi/100' = -0.0314159"));
}

TEST(ScenarioRanges, PeriodZeroForContinuousLawToo) {
  const std::string yaml = edit(edit(kValid, "  period: 0.1", "  period: 0"), "law: sampled", "law: continuous");
  EXPECT_TRUE(fails_at(yaml, 17, "controller.period", "> 0"));
}

TEST(ScenarioRanges, TFinalZero) {
  EXPECT_TRUE(fails_at(edit(kValid, "  t_final: 10", "  t_final: 0"), 19, "simulation.t_final", "> 0"));
}

TEST(ScenarioRanges, OutputPeriodNegative) {
  EXPECT_TRUE(fails_at(kValid + "  output_period: -1\n", 20, "simulation.output_period",
                       "expected an output period (seconds) > 0, got -1"));
}

TEST(ScenarioRanges, OutputPeriodLongerThanTFinal) {
  EXPECT_TRUE(fails_at(kValid + "  output_period: 20\n", 20, "simulation.output_period",
                       "output_period 20 is longer than t_final 10"));
}

TEST(ScenarioRanges, DefaultOutputPeriodLongerThanTFinal) {
  EXPECT_TRUE(fails_at(edit(kValid, "  t_final: 10", "  t_final: 0.05"), 19, "simulation.output_period",
                       "the default output_period 0.1 (the controller period) is longer than t_final 0.05"));
}

TEST(ScenarioRanges, ToleranceZero) {
  EXPECT_TRUE(fails_at(kValid + "  tolerances: {abs: 0}\n", 20, "simulation.tolerances.abs",
                       "expected a tolerance > 0, got 0"));
}

TEST(ScenarioRanges, PeWindowNegative) {
  EXPECT_TRUE(fails_at(kValid + "analysis: {pe_window: -1}\n", 20, "analysis.pe_window", "> 0, got -1"));
}

TEST(ScenarioRanges, WeightZero) {
  EXPECT_TRUE(fails_at(edit(kValid, "[1, 2, 2.0]", "[1, 2, 0]"), 12, "graph.edges[1]",
                       "expected the edge weight a_ij > 0, got 0"));
}

TEST(ScenarioRanges, WeightNegative) {
  EXPECT_TRUE(fails_at(edit(kValid, "[1, 2, 2.0]", "[1, 2, -2]"), 12, "graph.edges[1]",
                       "weight a_ij > 0, got -2"));
}

// ---- non-finite numbers ---------------------------------------------------------------------

TEST(ScenarioNonFinite, InfinityGain) {
  EXPECT_TRUE(fails_at(edit(kValid, "  kv: 1\n", "  kv: .inf\n"), 15, "controller.kv",
                       "'.inf' is not finite; expected a finite number"));
}

TEST(ScenarioNonFinite, NanPeriod) {
  EXPECT_TRUE(fails_at(edit(kValid, "  period: 0.1", "  period: .nan"), 17, "controller.period",
                       "'.nan' is not finite"));
}

TEST(ScenarioNonFinite, DivisionByZero) {
  EXPECT_TRUE(fails_at(edit(kValid, "  t_final: 10", "  t_final: 1/0"), 19, "simulation.t_final",
                       "'1/0' evaluates to inf; expected a finite number"));
}

TEST(ScenarioNonFinite, NegativeInfinityInAPose) {
  EXPECT_TRUE(fails_at(edit(kValid, "[0, 1, 0], offset", "[0, -.inf, 0], offset"), 8,
                       "robots[1].pose[1]", "is not finite"));
}

TEST(ScenarioNonFinite, LiteralOutOfRange) {
  EXPECT_TRUE(fails_at(edit(kValid, "  pose: [0, 0, 0]", "  pose: [1e999, 0, 0]"), 3,
                       "leader.pose[0]", "'1e999' is not a finite double"));
}

TEST(ScenarioNonFinite, SpelledInfinity) {
  EXPECT_TRUE(fails_at(edit(kValid, "[1, 2, 2.0]", "[1, 2, inf]"), 12, "graph.edges[1]", "not a finite"));
}

TEST(ScenarioNonFinite, ConstantExpressionThatDoesNotParse) {
  EXPECT_TRUE(fails_at(edit(kValid, "[1, 0, 0]", "[1, 0, 2*pi/]"), 7, "robots[0].pose[2]",
                       "'2*pi/' is not a number or a constant expression"));
}

TEST(ScenarioNonFinite, ConstantExpressionMayNotUseTime) {
  EXPECT_TRUE(fails_at(edit(kValid, "  kv: 1\n", "  kv: 2*t\n"), 15, "controller.kv",
                       "is not a number or a constant expression"));
}

// ---- the graph ----------------------------------------------------------------------------

TEST(ScenarioGraph, EdgeFromUnknownRobot) {
  EXPECT_TRUE(fails_at(edit(kValid, "[1, 2, 2.0]", "[3, 2, 2.0]"), 12, "graph.edges[1]",
                       "edge 3 -> 2 starts at unknown node 3 (nodes are 0 = leader, 1..2 = robots)"));
}

TEST(ScenarioGraph, EdgeToUnknownRobot) {
  EXPECT_TRUE(fails_at(edit(kValid, "- [0, 1]", "- [0, 5]"), 11, "graph.edges[0]",
                       "edge 0 -> 5 ends at unknown node 5"));
}

TEST(ScenarioGraph, NegativeNode) {
  EXPECT_TRUE(fails_at(edit(kValid, "- [0, 1]", "- [-1, 1]"), 11, "graph.edges[0]", "starts at unknown node -1"));
}

TEST(ScenarioGraph, EdgeIntoTheLeader) {
  EXPECT_TRUE(fails_at(edit(kValid, "[1, 2, 2.0]", "[1, 0]"), 12, "graph.edges[1]",
                       "ends at the leader (node 0), which listens to no one"));
}

TEST(ScenarioGraph, SelfLoop) {
  EXPECT_TRUE(fails_at(edit(kValid, "[1, 2, 2.0]", "[2, 2, 2.0]"), 12, "graph.edges[1]",
                       "self-loop 2 -> 2"));
}

TEST(ScenarioGraph, DuplicateEdge) {
  EXPECT_TRUE(fails_at(edit(kValid, "    - [1, 2, 2.0]\n", "    - [1, 2, 2.0]\n    - [1, 2]\n"), 13,
                       "graph.edges[2]", "duplicate edge 1 -> 2 (also graph.edges[1] (line 12))"));
}

TEST(ScenarioGraph, OppositeEdgesAreNotDuplicates) {
  const std::string yaml = edit(kValid, "    - [1, 2, 2.0]\n", "    - [1, 2, 2.0]\n    - [2, 1]\n");
  EXPECT_EQ(load_scenario_text(yaml, "t").graph.edges().size(), 3u);
}

TEST(ScenarioGraph, NoSpanningTreeNamesTheUnreachableRobot) {
  const std::string yaml =
      edit(kValid, "offset: [0, 1]}\n", "offset: [0, 1]}\n  - {id: 3, pose: [0, 0, 0]}\n");
  EXPECT_TRUE(fails_at(yaml, 12, "graph.edges",
                       "robot 3 cannot be reached from the leader (node 0); Assumption 3"));
}

TEST(ScenarioGraph, NoSpanningTreeNamesEveryUnreachableRobot) {
  const std::string path = kData + "unreachable.yaml";
  try {
    load_scenario_file(path);
    ADD_FAILURE() << "loaded";
  } catch (const InputError& e) {
    EXPECT_TRUE(located(e, path, 11, "graph.edges",
                        "robots 3, 4 cannot be reached from the leader (node 0)"));
  }
}

TEST(ScenarioGraph, NoEdgeFromTheLeader) {
  EXPECT_TRUE(fails_at(edit(kValid, "- [0, 1]", "- [2, 1]"), 11, "graph.edges",
                       "robots 1, 2 cannot be reached from the leader (node 0)"));
}

TEST(ScenarioGraph, NoEdgesAtAll) {
  EXPECT_TRUE(fails_at(edit(kValid, "  edges:\n    - [0, 1]\n    - [1, 2, 2.0]\n", "  edges: []\n"),
                       10, "graph.edges", "robots 1, 2 cannot be reached"));
}

// ---- robots ---------------------------------------------------------------------------------

TEST(ScenarioRobots, DuplicateId) {
  EXPECT_TRUE(fails_at(edit(kValid, "{id: 2,", "{id: 1,"), 8, "robots[1].id",
                       "duplicate robot id 1 (also robots[0] (line 7))"));
}

TEST(ScenarioRobots, IdOutOfRange) {
  EXPECT_TRUE(fails_at(edit(kValid, "{id: 2,", "{id: 3,"), 8, "robots[1].id",
                       "robot id 3 is out of range: with 2 robots the ids must be 1..2, each once"));
}

TEST(ScenarioRobots, IdZero) {
  EXPECT_TRUE(fails_at(edit(kValid, "{id: 1,", "{id: 0,"), 7, "robots[0].id", "robot id 0 is out of range"));
}

TEST(ScenarioRobots, EmptyList) {
  EXPECT_TRUE(fails_at(edit(kValid, "robots:\n  - {id: 1, pose: [1, 0, 0]}\n  - {id: 2, pose: [0, 1, 0], offset: [0, 1]}\n",
                            "robots: []\n"),
                       6, "robots", "expected at least one robot"));
}

// ---- expressions and the law ------------------------------------------------------------------

TEST(ScenarioExpressions, DoesNotParse) {
  EXPECT_TRUE(fails_at(edit(kValid, "  v: \"1 + 0.1*sin(t)\"", "  v: \"1 + \""), 4, "leader.v",
                       "expression '1 + "));
}

TEST(ScenarioExpressions, UnknownVariable) {
  EXPECT_TRUE(fails_at(edit(kValid, "  omega: \"0.5\"", "  omega: \"x * 2\""), 5, "leader.omega",
                       "does not parse"));
}

TEST(ScenarioExpressions, InfiniteAtTimeZero) {
  EXPECT_TRUE(fails_at(edit(kValid, "  v: \"1 + 0.1*sin(t)\"", "  v: \"1/t\""), 4, "leader.v",
                       "expression '1/t' is not finite at t = 0"));
}

TEST(ScenarioExpressions, NotANumberAtTimeZero) {
  EXPECT_TRUE(fails_at(edit(kValid, "  omega: \"0.5\"", "  omega: sqrt(t - 1)"), 5, "leader.omega",
                       "is not finite at t = 0"));
}

TEST(ScenarioExpressions, MultiLineTextIsRejectedOnOneLine) {
  EXPECT_TRUE(fails_at(edit(kValid, "  v: \"1 + 0.1*sin(t)\"\n", "  v: |\n    1 +\n    t\n"), 4,
                       "leader.v", "expected an expression on one line, got '1 +\\nt\\n'"));
}

TEST(ScenarioLaw, UnknownLawWithSuggestion) {
  EXPECT_TRUE(fails_at(edit(kValid, "  law: sampled", "  law: sampeld"), 14, "controller.law",
                       "unknown law 'sampeld' (did you mean 'sampled'?); expected one of continuous, "
                       "sampled, naive-hold"));
}

TEST(ScenarioLaw, UnknownLawWithoutSuggestion) {
  EXPECT_TRUE(fails_at(edit(kValid, "  law: sampled", "  law: pid"), 14, "controller.law",
                       "unknown law 'pid'; expected one of"));
}

// ---- order of the checks ------------------------------------------------------------------------

TEST(ScenarioCheckOrder, EarlierSectionFirst) {
  std::string yaml = edit(kValid, "  period: 0.1", "  period: 0");
  yaml = edit(yaml, "  pose: [0, 0, 0]", "  pose: [0, 0]");
  EXPECT_TRUE(fails_at(yaml, 3, "leader.pose", "3 numbers"));
}

TEST(ScenarioCheckOrder, MissingKeyBeforeBadValueInTheSameMap) {
  std::string yaml = edit(kValid, "  kv: 1\n", "  kv: -1\n");
  yaml = edit(yaml, "  komega: 0.5\n", "");
  EXPECT_TRUE(fails_at(yaml, 14, "controller.komega", "missing required key 'komega'"));
}

// ---- nothing foreign escapes ----------------------------------------------------------------------
// Every prefix and many one-byte mutations of the paper file either load or throw an
// InputError with a one-line message; any other exception or a crash fails.

void expect_clean(const std::string& text, const std::string& what) {
  try {
    load_scenario_text(text, "fuzz.yaml");
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().file, "fuzz.yaml") << what;
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << what << ": " << e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << what << ": foreign exception " << e.what();
  } catch (...) {
    ADD_FAILURE() << what << ": non-standard exception";
  }
}

std::string paper_text() {
  std::ifstream in(COTRACK_SOURCE_DIR "/scenarios/paper.yaml");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(ScenarioRobustness, EveryPrefixOfThePaperFile) {
  const std::string text = paper_text();
  ASSERT_GT(text.size(), 500u);
  for (std::size_t n = 0; n <= text.size(); ++n)
    expect_clean(text.substr(0, n), "prefix of " + std::to_string(n) + " bytes");
}

TEST(ScenarioRobustness, OneByteMutationsOfThePaperFile) {
  const std::string text = paper_text();
  const std::string alphabet = ":[]{},-#'\"\t\n !&*|>0123456789.eax";
  std::uint64_t state = 0x9E3779B97F4A7C15ull;  // fixed seed: the same mutations every run
  const auto next = [&] {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<std::size_t>(state >> 33);
  };
  for (int k = 0; k < 3000; ++k) {
    std::string mutated = text;
    const std::size_t pos = next() % mutated.size();
    mutated[pos] = alphabet[next() % alphabet.size()];
    expect_clean(mutated, "mutation at byte " + std::to_string(pos));
  }
}

}  // namespace
}  // namespace cotrack
