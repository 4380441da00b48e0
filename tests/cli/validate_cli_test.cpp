// `cotrack validate` prints a short block of the imperfections that are on, and nothing of
// the kind for the ideal loop.

#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "cli/cli_support.hpp"
#include "support/source_files.hpp"

namespace {

using cotrack::testing::run_command;
using cotrack::testing::TempDir;

using cotrack::testing::kPaperYaml;

std::string quoted(const std::string& s) { return "'" + s + "'"; }

TEST(ValidateCli, TheIdealPaperScenarioHasNoImperfectionBlock) {
  const auto r = run_command("validate " + quoted(kPaperYaml));
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(r.output.find("imperfections"), std::string::npos) << r.output;
}

TEST(ValidateCli, PrintsTheImperfectionsThatAreOn) {
  const auto r = run_command("validate " + quoted(kPaperYaml) +
                             " --set seed=5 --set network.delay=0.02 --set network.loss=0.3"
                             " --set 'sensing.noise={x: 0.01}' --set 'clocks.phase={uniform: [0, 0.04]}'");
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("imperfections (seed 5):"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("network   delay 0.02 s per message; loss 0.3 per message (Bernoulli)"),
            std::string::npos) << r.output;
  EXPECT_NE(r.output.find("sensing   noise σ x 0.01 m, y 0 m, θ 0 rad"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("clocks    phase "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("drift 0 ppm, jitter 0 s (over the 4 robots)"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("    graph     "), std::string::npos) << r.output;  // static graph: no line
}

TEST(ValidateCli, PrintsTheScheduleAndTheModesWithoutSpanningTree) {
  TempDir tmp;
  const std::string file = (tmp.path() / "modes.yaml").string();
  std::ofstream(file) << "name: modes\n"
                         "leader: {pose: [0, 0, 0], v: 1, omega: 0.5}\n"
                         "robots: [{id: 1, pose: [1, 0, 0]}, {id: 2, pose: [0, 1, 0]}]\n"
                         "graph:\n"
                         "  schedule:\n"
                         "    modes:\n"
                         "      - {from: 0, edges: [[0, 1], [1, 2]]}\n"
                         "      - {from: 10, edges: [[0, 2]]}\n"
                         "    repeat: 20\n"
                         "controller: {law: sampled, kv: 1, komega: 0.5, period: 0.1}\n"
                         "simulation: {t_final: 40}\n";
  const auto r = run_command("validate " + quoted(file));
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("graph     2 modes from t = 0, 10 s, repeating every 20 s"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("mode 1 has no spanning tree from the leader"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("edges     3"), std::string::npos) << r.output;  // the union
  EXPECT_NE(r.output.find("holds for the union of the modes"), std::string::npos) << r.output;
}

}  // namespace
