// Bad --set overrides: reported at file "--set", line 0, with the dotted key. Errors in
// what the file itself says stay located in the file.

#include <gtest/gtest.h>

#include <string>

#include "cotrack/io/scenario_file.hpp"
#include "io/scenario_test_support.hpp"

namespace cotrack {
namespace {

using test::edit;
using test::error_of;
using test::kValid;
using test::located;

::testing::AssertionResult set_fails(const std::string& override_text, const std::string& key,
                                     const std::string& fragment) {
  return located(error_of(kValid, {override_text}), "--set", 0, key, fragment);
}

TEST(OverrideErrors, UnknownKeyWithSuggestion) {
  EXPECT_TRUE(set_fails("controller.perod=0.1", "controller.perod",
                        "unknown key 'perod' in controller (did you mean 'period'?); expected one "
                        "of law, kv, komega, period"));
}

TEST(OverrideErrors, UnknownSection) {
  EXPECT_TRUE(set_fails("controler.period=0.1", "controler.period",
                        "unknown key 'controler' at the top level (did you mean 'controller'?)"));
}

TEST(OverrideErrors, UnknownKeyDeepInsideAList) {
  EXPECT_TRUE(set_fails("robots[0].heading=1", "robots[0].heading",
                        "unknown key 'heading' in robots[0]; expected one of id, pose, offset"));
}

TEST(OverrideErrors, PositionInSomethingThatIsNotAList) {
  EXPECT_TRUE(set_fails("controller[0]=1", "controller[0]", "controller is not a list"));
}

TEST(OverrideErrors, KeyUnderAValue) {
  EXPECT_TRUE(set_fails("name.first=x", "name.first", "name holds a value, not keys"));
}

TEST(OverrideErrors, NotKeyEqualsValue) {
  EXPECT_TRUE(set_fails("controller.period", "", "'controller.period' is not KEY=VALUE"));
}

TEST(OverrideErrors, KeyWithBadSyntax) {
  EXPECT_TRUE(set_fails("robots[x].pose=[0,0,0]", "robots[x].pose", "is not a key"));
  EXPECT_TRUE(set_fails("=1", "", "'' is not a key"));
  EXPECT_TRUE(set_fails("controller..kv=1", "controller..kv", "is not a key"));
}

TEST(OverrideErrors, ValueThatIsNotYaml) {
  EXPECT_TRUE(set_fails("robots[0].pose=[1, 2", "robots[0].pose", "value '[1, 2' is not valid YAML"));
}

TEST(OverrideErrors, ListPositionOutOfRange) {
  EXPECT_TRUE(set_fails("robots[5].pose=[0,0,0]", "robots[5].pose",
                        "cannot set robots[5].pose: robots has 2 entries in test.yaml line 7"));
}

TEST(OverrideErrors, IntoAValueOfTheFile) {
  const InputError e = error_of(kValid + "analysis: 5\n", {"analysis.pe_window=3"});
  EXPECT_TRUE(located(e, "--set", 0, "analysis.pe_window",
                      "cannot set analysis.pe_window: analysis is a value in test.yaml line 20, not a map"));
}

TEST(OverrideErrors, ValueOutOfRange) {
  EXPECT_TRUE(set_fails("controller.period=-1", "controller.period", "> 0, got -1"));
}

TEST(OverrideErrors, NonFiniteValue) {
  EXPECT_TRUE(set_fails("controller.kv=.inf", "controller.kv", "is not finite"));
}

TEST(OverrideErrors, ExpressionNotFiniteAtZero) {
  EXPECT_TRUE(set_fails("leader.omega=1/t", "leader.omega", "is not finite at t = 0"));
}

TEST(OverrideErrors, UnknownLaw) {
  EXPECT_TRUE(set_fails("controller.law=fast", "controller.law", "unknown law 'fast'"));
}

TEST(OverrideErrors, PoseOfWrongLength) {
  EXPECT_TRUE(set_fails("robots[0].pose=[0,0]", "robots[0].pose", "a list of 3 numbers"));
}

TEST(OverrideErrors, ElementOfASetValue) {
  EXPECT_TRUE(set_fails("robots[0].pose=[0,zero,0]", "robots[0].pose[1]", "'zero' is not a number"));
}

TEST(OverrideErrors, MissingKeyInASetMap) {
  EXPECT_TRUE(set_fails("robots[0]={id: 1}", "robots[0].pose", "missing required key 'pose'"));
}

TEST(OverrideErrors, GraphBrokenBySetEdge) {
  // The edge itself is fine; the graph it leaves has no spanning tree. That is a property of
  // the file's edge list, so it is reported there.
  const InputError e = error_of(kValid, {"graph.edges[0]=[2,1]"});
  EXPECT_TRUE(located(e, "test.yaml", 11, "graph.edges", "robots 1, 2 cannot be reached"));
}

TEST(OverrideErrors, FileErrorsStayInTheFile) {
  const InputError e = error_of(edit(kValid, "  period: 0.1", "  period: 0"), {"controller.kv=2"});
  EXPECT_TRUE(located(e, "test.yaml", 17, "controller.period", "> 0, got 0"));
}

TEST(OverrideErrors, OverrideFixesTheFile) {
  const Scenario s = load_scenario_text(edit(kValid, "  period: 0.1", "  period: 0"), "t",
                                        {"controller.period=0.2"});
  EXPECT_EQ(s.controller.period_s, 0.2);
}

}  // namespace
}  // namespace cotrack
