// `controller.trigger`: what loads, and bad values as InputErrors naming file, line and key.
// Base text test::kValid (controller on lines 13–17; a trigger appended after line 17).

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "cotrack/io/scenario_file.hpp"
#include "io/scenario_test_support.hpp"

namespace cotrack {
namespace {

using test::edit;
using test::fails_at;
using test::kValid;

std::string with_trigger(const std::string& lines) {
  return edit(kValid, "  period: 0.1\n", "  period: 0.1\n  trigger:\n" + lines);  // trigger: line 18
}

TEST(TriggerKeys, PeriodicByDefault) {
  EXPECT_TRUE(load_scenario_text(kValid, "test.yaml").controller.trigger.periodic());
}

TEST(TriggerKeys, AThresholdWithItsPredictor) {
  const Scenario s = load_scenario_text(
      with_trigger("    rule: threshold\n    c0: 0.01\n    c1: 0.5\n    alpha: 0.2\n    predictor: leader\n"),
      "test.yaml");
  const TriggerSpec& t = s.controller.trigger;
  EXPECT_EQ(t.rule, TriggerRule::threshold);
  EXPECT_EQ(t.c0, 0.01);
  EXPECT_EQ(t.c1, 0.5);
  EXPECT_EQ(t.alpha, 0.2);
  EXPECT_EQ(t.predictor, TriggerPredictor::leader);
  // Defaults: c0 = c1 = alpha = 0, predictor hold; and through an override.
  const Scenario o = load_scenario_text(kValid, "test.yaml", {"controller.trigger={rule: threshold, c0: 2}"});
  EXPECT_EQ(o.controller.trigger.c0, 2.0);
  EXPECT_EQ(o.controller.trigger.c1, 0.0);
  EXPECT_EQ(o.controller.trigger.predictor, TriggerPredictor::hold);
}

TEST(TriggerKeys, BadValuesNameTheirKey) {
  EXPECT_TRUE(fails_at(with_trigger("    rule: thresold\n"), 19, "controller.trigger.rule",
                       "unknown rule 'thresold' (did you mean 'threshold'?)"));
  EXPECT_TRUE(fails_at(with_trigger("    rule: threshold\n    c0: -0.1\n"), 20, "controller.trigger.c0", "-0.1"));
  EXPECT_TRUE(fails_at(with_trigger("    rule: threshold\n    c1: x\n"), 20, "controller.trigger.c1", ""));
  EXPECT_TRUE(fails_at(with_trigger("    rule: threshold\n    alpha: -1\n"), 20, "controller.trigger.alpha", "-1"));
  EXPECT_TRUE(fails_at(with_trigger("    rule: threshold\n    predictor: leeder\n"), 20,
                       "controller.trigger.predictor", "unknown predictor 'leeder' (did you mean 'leader'?)"));
  EXPECT_TRUE(fails_at(with_trigger("    c0: 1\n"), 19, "controller.trigger.rule", "missing required key 'rule'"));
  EXPECT_TRUE(fails_at(with_trigger("    rule: threshold\n    c2: 1\n"), 20, "controller.trigger.c2", "unknown key"));
}

TEST(TriggerKeys, OnlyTheSampledLawsBroadcastAtSamples) {
  EXPECT_TRUE(fails_at(edit(with_trigger("    rule: threshold\n"), "law: sampled", "law: continuous"), 19,
                       "controller.trigger", "controller.law is continuous"));
  EXPECT_TRUE(fails_at(edit(with_trigger("    rule: threshold\n"), "law: sampled", "law: kanayama"), 19,
                       "controller.trigger", "controller.law is kanayama-sampled"));
  // A periodic trigger is the default behaviour, allowed with any law.
  EXPECT_NO_THROW(load_scenario_text(edit(with_trigger("    rule: periodic\n"), "law: sampled", "law: continuous"),
                                     "test.yaml"));
}

TEST(TriggerKeys, HoldCannotMeetCompensatingReceivers) {
  EXPECT_TRUE(fails_at(with_trigger("    rule: threshold\n") + "network: {compensation: leader}\n", 19,
                       "controller.trigger.predictor", "use predictor: leader"));
}

}  // namespace
}  // namespace cotrack
