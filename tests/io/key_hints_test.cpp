// Hints in the scenario reader's messages: a key written at the wrong level names where it
// belongs, and a YAML syntax error says what to check. Still one InputError naming file,
// line and key (the CLI's exit status 2: tests/cli/bad_input_test.cpp).

#include <gtest/gtest.h>

#include <string>

#include "cotrack/io/scenario_file.hpp"
#include "io/scenario_test_support.hpp"

namespace cotrack {
namespace {

using test::edit;
using test::error_of;
using test::fails_at;
using test::kValid;

// ---- a key at the wrong level ----------------------------------------------------------

TEST(WrongLevelHint, ATopLevelKeyOfAnotherSectionNamesIt) {
  EXPECT_TRUE(fails_at(kValid + "period: 0.05\n", 20, "period",
                       "unknown key 'period' (did you mean controller.period?); expected one of name, leader"));
  EXPECT_TRUE(fails_at(kValid + "t_final: 5\n", 20, "t_final", "(did you mean simulation.t_final?)"));
}

TEST(WrongLevelHint, AKeyInTheWrongSectionNamesTheRightOne) {
  // t_final written under controller (line 18 is then the new key).
  EXPECT_TRUE(fails_at(edit(kValid, "  period: 0.1\n", "  period: 0.1\n  t_final: 10\n"), 18, "controller.t_final",
                       "unknown key 't_final' (did you mean simulation.t_final?); expected one of law, kv"));
  // A robot's key at the leader: list positions are shown as [k].
  EXPECT_TRUE(fails_at(edit(kValid, "  omega: \"0.5\"\n", "  omega: \"0.5\"\n  offset: [0, 1]\n"), 6,
                       "leader.offset", "(did you mean robots[k].offset?)"));
}

TEST(WrongLevelHint, SeveralPlacesAreListed) {
  EXPECT_TRUE(fails_at(kValid + "jitter: 0.001\n", 20, "jitter", "(did you mean clocks.jitter or clocks.robots[k].jitter?)"));
}

TEST(WrongLevelHint, ATypoOfAKeyElsewhereIsNamedToo) {
  EXPECT_TRUE(fails_at(kValid + "perod: 0.05\n", 20, "perod", "(did you mean controller.period?)"));
}

TEST(WrongLevelHint, ATypoAtTheSameLevelComesFirst) {
  const InputError e = error_of(edit(kValid, "  period: 0.1\n", "  perod: 0.1\n"));
  EXPECT_NE(std::string(e.what()).find("(did you mean 'period'?)"), std::string::npos) << e.what();
  EXPECT_EQ(std::string(e.what()).find("controller.period?"), std::string::npos) << e.what();
}

// clocks.drift → 'drift_ppm': tests/io/imperfection_errors_test.cpp (ClockErrors.UnknownKey).

TEST(WrongLevelHint, ANearNameInsideTheSameMapIsNotATypoOfIt) {
  // graph.nodes is not graph.schedule.modes: no hint, only the keys graph holds.
  const InputError e = error_of(edit(kValid, "graph:\n", "graph:\n  nodes: 3\n"));
  EXPECT_NE(std::string(e.what()).find("unknown key 'nodes'; expected one of edges, schedule"), std::string::npos)
      << e.what();
}

TEST(WrongLevelHint, NoHintForAKeyTheFormatDoesNotKnow) {
  const InputError e = error_of(kValid + "colour: red\n");
  EXPECT_EQ(std::string(e.what()).find("did you mean"), std::string::npos) << e.what();
}

TEST(WrongLevelHint, SetNamesTheRightPlaceToo) {
  const InputError e = error_of(kValid, {"period=0.05"});
  EXPECT_EQ(e.where().file, "--set");
  EXPECT_NE(std::string(e.what()).find("unknown key 'period' at the top level (did you mean controller.period?)"),
            std::string::npos)
      << e.what();
}

// ---- YAML syntax: the line, and what to check ------------------------------------------

TEST(SyntaxHint, AMissingColonIsSuggested) {
  // "leader" without its colon: yaml-cpp stops at the next line's value.
  const InputError e = error_of(edit(kValid, "leader:\n", "leader\n"));
  EXPECT_EQ(e.where().file, "test.yaml");
  EXPECT_EQ(e.where().line, 3);
  EXPECT_NE(std::string(e.what()).find("malformed YAML: illegal map value"), std::string::npos) << e.what();
  EXPECT_NE(std::string(e.what()).find("check for a key without its colon on this line or the one above"),
            std::string::npos)
      << e.what();
}

TEST(SyntaxHint, BadIndentationSaysSo) {
  const InputError e = error_of(edit(kValid, "  komega: 0.5\n", " komega: 0.5\n"));
  EXPECT_EQ(e.where().line, 16) << e.what();
  EXPECT_NE(std::string(e.what()).find("check the indentation"), std::string::npos) << e.what();
}

TEST(SyntaxHint, ATabIsNamedWithItsLine) {
  const InputError e = error_of(edit(kValid, "  kv: 1\n", "\tkv: 1\n"));
  EXPECT_EQ(e.where().line, 15) << e.what();
  EXPECT_NE(std::string(e.what()).find("line 15 is indented with a tab; YAML indents with spaces only"),
            std::string::npos)
      << e.what();
}

TEST(SyntaxHint, AnUnclosedBracketSaysSo) {
  const InputError e = error_of(edit(kValid, "  pose: [0, 0, 0]\n", "  pose: [0, 0, 0\n"));
  EXPECT_NE(std::string(e.what()).find("check that every '[' has its ']'"), std::string::npos) << e.what();
}

}  // namespace
}  // namespace cotrack
