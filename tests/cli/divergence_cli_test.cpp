// Issue 19 on a scenario of one's own (tests/cli/data/hexagon.yaml: six robots, a 1.5 m
// hexagon, a leader on a circle, a directed ring, T0 = 0.05 s, 150 s):
// - one divergence rule: every consumer, driven below the θ-limit (1.62 s) at T0 = 1.6 s,
//   reports the divergence the same way (run on both engines, fleet, sweep, compare,
//   analyze's period sweep);
// - analysis.threshold scales the convergence criterion, and every report names it;
// - analyze always answers: certificates before the search, a bounded search, a plain line
//   and exit 0 when no period meets the criterion.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "cli/cli_support.hpp"
#include "support/csv_files.hpp"
#include "support/text_files.hpp"

namespace {

namespace fs = std::filesystem;
using cotrack::testing::run_command;
using cotrack::testing::csv_column;
using cotrack::testing::csv_rows;
using cotrack::testing::read_json;
using cotrack::testing::slurp;
using cotrack::testing::TempDir;
using json = nlohmann::json;

const std::string kHexagon = std::string(COTRACK_SOURCE_DIR) + "/tests/cli/data/hexagon.yaml";
const std::string kAt16 = " --set controller.period=1.6 --set simulation.output_period=1.6";



TEST(DivergenceCli, EveryConsumerReportsTheHexagonDivergingBelowItsThetaLimit) {
  TempDir tmp;
  const fs::path& d = tmp.path();
  // cotrack run, both engines: exit 1, summary.json diverged with diverged_at_s, the header says where.
  double at[2] = {0, 0};
  for (const char* engine : {"general", "fleet"}) {
    SCOPED_TRACE(engine);
    const fs::path out = d / (std::string("run-") + engine);
    const auto r = run_command("run " + kHexagon + kAt16 + " --engine " + engine + " --out " + out.string());
    EXPECT_EQ(r.status, 1) << r.output;
    EXPECT_NE(r.output.find("DIVERGED at t = "), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("exceeded simulation.divergence_bound = 1000000 at t = "), std::string::npos) << r.output;
    EXPECT_EQ(r.output.find("000000.000000"), std::string::npos) << r.output;  // one number format
    const json s = read_json(out / "summary.json");
    EXPECT_TRUE(s["diverged"].get<bool>());
    ASSERT_TRUE(s["diverged_at_s"].is_number());
    at[std::string(engine) == "fleet"] = s["diverged_at_s"].get<double>();
    EXPECT_LT(s["diverged_at_s"].get<double>(), 150.0);
    EXPECT_GT(s["diverged_at_s"].get<double>(), s["t_final_s"].get<double>());  // the outputs end before it
    EXPECT_LE(s["final_max_error"].get<double>(), 1e6);  // every output kept obeys the rule
    EXPECT_FALSE(s.contains("diverged_at"));
  }
  EXPECT_LE(at[0], at[1]);  // the general simulator at the step, the fleet engine at the sample after
  EXPECT_LE(at[1] - at[0], 1.6 + 1e-9);

  // cotrack fleet: the same keys, the same exit status.
  {
    const auto r = run_command("fleet " + kHexagon + kAt16 + " --out " + (d / "fleet").string());
    EXPECT_EQ(r.status, 1) << r.output;
    const json s = read_json(d / "fleet" / "summary.json");
    EXPECT_TRUE(s["diverged"].get<bool>());
    EXPECT_EQ(s["diverged_at_s"].get<double>(), at[1]);  // the fleet engine, the same sample
    EXPECT_NE(s["diverged_reason"].get<std::string>().find("divergence_bound"), std::string::npos);
    EXPECT_FALSE(s.contains("diverged_at"));
  }
  // cotrack sweep: its diverged column, and the threshold it judged by.
  {
    const auto r = run_command("sweep " + kHexagon + kAt16 + " --runs 1 --threads 1 --out " + (d / "sweep.csv").string());
    EXPECT_EQ(r.status, 0) << r.output;
    const auto rows = csv_rows(d / "sweep.csv");
    ASSERT_EQ(rows.size(), 2u);
    EXPECT_EQ(rows[1][csv_column(rows[0], "diverged")], "1");
    EXPECT_EQ(rows[1][csv_column(rows[0], "threshold")], "0.001");
  }
  // cotrack compare: the diverged column and exit 1.
  {
    const auto r = run_command("compare " + kHexagon + kAt16 + " --laws sampled --out " + (d / "compare").string());
    EXPECT_EQ(r.status, 1) << r.output;
    const auto rows = csv_rows(d / "compare" / "compare.csv");
    ASSERT_EQ(rows.size(), 2u);
    EXPECT_EQ(rows[1][csv_column(rows[0], "diverged")], "1");
  }
  // analyze's period sweep (the empirical search's trials): not converged, max error inf.
  {
    const auto r = run_command("analyze " + kHexagon + " --no-empirical --sweep-period 1.5:1.6:2 --out " +
                               (d / "analyze").string());
    EXPECT_EQ(r.status, 0) << r.output;
    const auto rows = csv_rows(d / "analyze" / "sampling.csv");
    ASSERT_EQ(rows.size(), 3u);
    EXPECT_EQ(rows[2][0], "1.6");
    EXPECT_EQ(rows[2][csv_column(rows[0], "max_error")], "inf");
    EXPECT_EQ(rows[2][csv_column(rows[0], "converged")], "0");
  }
}

TEST(DivergenceCli, TheThresholdScalesWithTheFormationAndEveryReportNamesIt) {
  TempDir tmp;
  const fs::path& d = tmp.path();
  // Default 1e-3: the hexagon's error levels off near 8e-3 m, so it never settles.
  auto r = run_command("run " + kHexagon + " --out " + (d / "abs").string());
  ASSERT_EQ(r.status, 0) << r.output;
  const json a = read_json(d / "abs" / "summary.json");
  EXPECT_EQ(a["settling_threshold"].get<double>(), 1e-3);
  EXPECT_TRUE(a["settling_time_s"].is_null());
  const double final_e = a["final_max_error"].get<double>();
  EXPECT_GT(final_e, 1e-3);
  // {relative: 0.01}: 1% of the hexagon's size, its diameter 3 m: 0.03 m, above the final error.
  r = run_command("run " + kHexagon + " --set 'analysis.threshold={relative: 0.01}' --out " + (d / "rel").string());
  ASSERT_EQ(r.status, 0) << r.output;
  const json b = read_json(d / "rel" / "summary.json");
  EXPECT_DOUBLE_EQ(b["settling_threshold"].get<double>(), 0.03);
  ASSERT_TRUE(b["settling_time_s"].is_number());
  EXPECT_LT(b["settling_time_s"].get<double>(), 150.0);
  EXPECT_EQ(b["final_max_error"].get<double>(), final_e);  // the run itself is the same
  EXPECT_NE(r.output.find("settling time (< 0.03)"), std::string::npos) << r.output;
  // An absolute number, on the sweep: its column says which threshold each row used.
  r = run_command("sweep " + kHexagon + " --set analysis.threshold=0.02 --runs 1 --threads 1 --out " +
                  (d / "sweep.csv").string());
  ASSERT_EQ(r.status, 0) << r.output;
  const auto rows = csv_rows(d / "sweep.csv");
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[1][csv_column(rows[0], "threshold")], "0.02");
  EXPECT_FALSE(rows[1][csv_column(rows[0], "settling_time")].empty());
  // Bad values are bad input, naming the key.
  r = run_command("run " + kHexagon + " --set analysis.threshold=-1 --out " + (d / "bad").string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("analysis.threshold"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(d / "bad"));
  r = run_command("run " + kHexagon + " --set 'analysis.threshold={fraction: 1}' --out " + (d / "bad").string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("unknown key"), std::string::npos) << r.output;
}

TEST(DivergenceCli, AnalyzeAnswersWhenNoPeriodMeetsTheCriterion) {
  TempDir tmp;
  const fs::path json_path = tmp.path() / "hex.json";
  const auto r = run_command("analyze " + kHexagon + " --empirical-budget 1 --json " + json_path.string());
  EXPECT_EQ(r.status, 0) << r.output;
  // The certificates come first, the search's answer after them, in one plain line.
  const auto theta = r.output.find("θ-limit");
  const auto none = r.output.find("no empirical limit: no sampling period from 0.05 s down to ");
  ASSERT_NE(theta, std::string::npos) << r.output;
  ASSERT_NE(none, std::string::npos) << r.output;
  EXPECT_LT(theta, none);
  EXPECT_NE(r.output.find("E(t_final) < 0.001 (analysis.threshold)"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("raise simulation.t_final, or set a larger analysis.threshold"), std::string::npos);
  EXPECT_EQ(r.output.find("internal error"), std::string::npos);
  EXPECT_EQ(r.output.find("empirical search:"), std::string::npos);  // no progress on a pipe
  const json j = read_json(json_path);
  EXPECT_FALSE(j["sampling"]["empirical_found"].get<bool>());
  EXPECT_NE(j["sampling"]["empirical_reason"].get<std::string>().find("analysis.threshold"), std::string::npos);
  EXPECT_TRUE(j["sampling"]["theta_limit"].is_number());
  EXPECT_TRUE(j["sampling"]["T1_star"].is_number());
  EXPECT_FALSE(j["sampling"].contains("empirical_limit"));
  EXPECT_GE(j["sampling"]["empirical_trials"].get<int>(), 1);
}

TEST(DivergenceCli, AnalyzeFindsTheLimitWithARelativeThreshold) {
  TempDir tmp;
  const fs::path json_path = tmp.path() / "hex.json";
  const auto r = run_command("analyze " + kHexagon + " --set 'analysis.threshold={relative: 0.01}' --json " +
                             json_path.string());
  EXPECT_EQ(r.status, 0) << r.output;
  const json j = read_json(json_path);
  const json& s = j["sampling"];
  ASSERT_TRUE(s.contains("empirical_limit")) << s.dump();
  EXPECT_FALSE(s.contains("empirical_found"));
  const double limit = s["empirical_limit"].get<double>(), failing = s["empirical_failing"].get<double>();
  EXPECT_GE(limit, 0.05);  // the scenario's own period converges under this criterion
  EXPECT_LT(limit, failing);
  EXPECT_LE(failing, 1.001 * s["theta_limit"].get<double>());
  EXPECT_NE(s["empirical_criterion"].get<std::string>().find("below 0.03"), std::string::npos);
}

TEST(DivergenceCli, AnalyzeRefusesABudgetThatIsNotPositive) {
  const auto r = run_command("analyze " + kHexagon + " --empirical-budget 0");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("--empirical-budget"), std::string::npos) << r.output;
}

}  // namespace
