// A handful of the property test's random scenarios (tests/support/random_scenario.hpp;
// the few hundred run in process: tests/use/random_scenarios_test.cpp) through the command
// line: run, analyze, sweep and compare each end within a wall-time bound with a documented
// exit status (0 ok, 1 diverged, 2 bad input; never an internal error or a signal), and
// exit 1 ⇔ summary.json's diverged (the divergence rule: kept outputs within the bound),
// exit 2 ⇔ what the loader or the command refuses, named in one line.

#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "cli/cli_support.hpp"
#include "support/random_scenario.hpp"
#include "support/text_files.hpp"

namespace {

namespace fs = std::filesystem;
using cotrack::testing::CommandResult;
using cotrack::testing::slurp;
using cotrack::testing::TempDir;
using json = nlohmann::json;

// Not a speed claim but "it ends": a command that hangs (a search without its budget, a loop
// that never reaches t_final) fails here instead of at ctest's 600 s timeout. Measured on these
// eight scenarios (2026-12-21, 2 cores): the slowest command, analyze with its 0.5 s empirical
// budget, took 0.50 s optimised and 0.63 s under ASan; 30 s leaves 48 times that for a loaded
// CI machine.
constexpr double kWallBoundS = 30.0;

CommandResult timed(const std::string& args) {
  const auto start = std::chrono::steady_clock::now();
  CommandResult r = cotrack::testing::run_command(args);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_LT(wall, kWallBoundS) << args;
  EXPECT_GE(r.status, 0) << "killed by a signal: " << args << "\n" << r.output;
  EXPECT_LE(r.status, 2) << args << "\n" << r.output;
  EXPECT_EQ(r.output.find("internal error"), std::string::npos) << args << "\n" << r.output;
  return r;
}


TEST(RandomScenariosCli, EveryCommandEndsWithADocumentedStatus) {
  TempDir tmp;
  int diverged = 0, refused = 0, fine = 0;
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    const cotrack::test::RandomScenario r = cotrack::test::random_scenario(seed);
    SCOPED_TRACE("seed " + std::to_string(seed) + ":\n" + r.yaml);
    const fs::path file = tmp.path() / ("random-" + std::to_string(seed) + ".yaml");
    std::ofstream(file) << r.yaml;
    const std::string f = file.string();

    const fs::path out = tmp.path() / ("run-" + std::to_string(seed));
    const CommandResult run = timed("run " + f + " --out " + out.string());
    if (!r.spanning_tree) {
      EXPECT_EQ(run.status, 2) << run.output;
      EXPECT_NE(run.output.find("graph.edges"), std::string::npos) << run.output;
      EXPECT_FALSE(fs::exists(out));
      ++refused;
      continue;
    }
    ASSERT_NE(run.status, 2) << run.output;
    const json s = json::parse(slurp(out / "summary.json"));
    EXPECT_EQ(run.status == 1, s["diverged"].get<bool>()) << run.output;
    EXPECT_EQ(s.contains("diverged_at_s"), s["diverged"].get<bool>());
    (run.status == 1 ? diverged : fine)++;

    const CommandResult analyze = timed("analyze " + f + " --empirical-budget 0.5 --json " +
                                        (tmp.path() / ("a-" + std::to_string(seed) + ".json")).string());
    if (r.law == "kanayama") {
      EXPECT_EQ(analyze.status, 2) << analyze.output;  // the paper's certificates are about its own law
      EXPECT_NE(analyze.output.find("controller.law"), std::string::npos) << analyze.output;
    } else {
      EXPECT_EQ(analyze.status, 0) << analyze.output;
    }

    const fs::path sweep = tmp.path() / ("s-" + std::to_string(seed) + ".csv");
    const CommandResult sw = timed("sweep " + f + " --param controller.kv=0.5:2:2 --out " + sweep.string());
    EXPECT_EQ(sw.status, 0) << sw.output;

    const fs::path cmp = tmp.path() / ("c-" + std::to_string(seed));
    const CommandResult c = timed("compare " + f + " --laws " + r.law + " --out " + cmp.string());
    ASSERT_NE(c.status, 2) << c.output;
    const std::string table = slurp(cmp / "compare.csv");
    const std::string row = table.substr(table.find('\n') + 1);
    EXPECT_EQ(c.status == 1, row.substr(row.rfind(',', row.size() - 2) + 1) == "1\n") << table;
    EXPECT_EQ(c.status, run.status) << "compare's row of the scenario's own law is its run";
  }
  EXPECT_GT(fine, 0);
  std::printf("8 random scenarios through the CLI: %d ran to the end, %d diverged, %d refused (no spanning tree)\n",
              fine, diverged, refused);
}

}  // namespace
