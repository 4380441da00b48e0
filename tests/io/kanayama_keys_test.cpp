// `controller.law: kanayama` and its gains kx, ky, ktheta: what loads, and bad values as
// InputErrors naming file, line and key. Base text test::kValid (controller on lines 13–17).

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
using test::load;


TEST(KanayamaKeys, WithAPeriodTheLawIsSampledWithoutItContinuous) {
  const Scenario s = load(edit(kValid, "law: sampled", "law: kanayama"));
  EXPECT_EQ(s.controller.law, Law::kanayama_sampled);
  EXPECT_EQ(s.controller.period_s, 0.1);
  const Scenario c = load(edit(edit(kValid, "law: sampled", "law: kanayama"), "  period: 0.1\n", ""));
  EXPECT_EQ(c.controller.law, Law::kanayama);
  // An override sees the file's period too.
  EXPECT_EQ(load(kValid, {"controller.law=kanayama"}).controller.law, Law::kanayama_sampled);
}

TEST(KanayamaKeys, GainsDefaultToKanayama1990AndCanBeSet) {
  const Scenario s = load(edit(kValid, "law: sampled", "law: kanayama"));
  EXPECT_EQ(s.controller.kanayama.kx, 10.0);
  EXPECT_EQ(s.controller.kanayama.ky, 64.0);
  EXPECT_EQ(s.controller.kanayama.ktheta, 16.0);
  const Scenario t = load(kValid, {"controller.law=kanayama", "controller.kx=2", "controller.ky=0.36",
                                   "controller.ktheta=2*0.6"});
  EXPECT_EQ(t.controller.kanayama.kx, 2.0);
  EXPECT_EQ(t.controller.kanayama.ky, 0.36);
  EXPECT_EQ(t.controller.kanayama.ktheta, 2 * 0.6);
}

TEST(KanayamaKeys, KanayamaNeedsNoPaperGains) {
  const std::string yaml =
      edit(edit(edit(kValid, "law: sampled", "law: kanayama"), "  kv: 1\n", ""), "  komega: 0.5\n", "");
  EXPECT_EQ(load(yaml).controller.law, Law::kanayama_sampled);
  // The paper's laws still need theirs.
  EXPECT_TRUE(fails_at(edit(kValid, "  kv: 1\n", ""), 14, "controller.kv", "missing required key 'kv'"));
}

TEST(KanayamaKeys, BadGainsNameTheirKey) {
  EXPECT_TRUE(fails_at(edit(kValid, "  period: 0.1\n", "  period: 0.1\n  kx: 0\n"), 18, "controller.kx",
                       "expected Kanayama's gain K_x (1/s) > 0, got 0"));
  EXPECT_TRUE(fails_at(edit(kValid, "  period: 0.1\n", "  period: 0.1\n  ky: -1\n"), 18, "controller.ky",
                       "> 0, got -1"));
  EXPECT_TRUE(fails_at(edit(kValid, "  period: 0.1\n", "  period: 0.1\n  ktheta: x\n"), 18, "controller.ktheta", ""));
}

TEST(KanayamaKeys, AnUnknownLawListsKanayama) {
  EXPECT_TRUE(fails_at(edit(kValid, "law: sampled", "law: kanayma"), 14, "controller.law",
                       "unknown law 'kanayma' (did you mean 'kanayama'?); expected one of continuous, sampled, "
                       "naive-hold, kanayama"));
}

TEST(KanayamaKeys, AGraphScheduleCannotActOnKanayama) {
  const std::string modes = edit(edit(kValid, "law: sampled", "law: kanayama"), "  edges:\n    - [0, 1]\n    - [1, 2, 2.0]\n",
                                 "  schedule:\n"                           // 10
                                 "    modes:\n"                            // 11
                                 "      - from: 0\n"                       // 12
                                 "        edges: [[0, 1], [1, 2, 2.0]]\n"  // 13
                                 "      - from: 5\n"                       // 14
                                 "        edges: [[0, 2], [2, 1]]\n");     // 15
  EXPECT_TRUE(fails_at(modes, 11, "graph.schedule", "Kanayama's law hears the leader directly"));
}

}  // namespace
}  // namespace cotrack
