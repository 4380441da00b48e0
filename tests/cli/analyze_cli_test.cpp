// `cotrack analyze` and `cotrack run --lyapunov` end to end.

#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "cli/cli_support.hpp"

namespace cotrack::testing {
namespace {

nlohmann::json read_json(const std::filesystem::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

TEST(AnalyzeCli, JsonHasEveryRequiredKeyAndTheRatios) {
  TempDir dir;
  const auto json_path = dir.path() / "report.json";
  const CommandResult r = run_command("analyze --json " + json_path.string());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("T1* ="), std::string::npos);
  EXPECT_NE(r.output.find("empirical limit"), std::string::npos);
  const nlohmann::json j = read_json(json_path);
  for (const char* k : {"M", "omega_bar", "T", "mu", "spanning_tree"})
    EXPECT_TRUE(j["assumptions"].contains(k)) << k;
  for (const char* k : {"H", "eigenvalues_H", "D", "lambda_min_Q", "lambda_min_D", "lambda_max_D", "norm_H", "norm_DH"})
    EXPECT_TRUE(j["graph"].contains(k)) << k;
  for (const char* k : {"epsilon", "gamma", "C0", "C0bar", "C1", "C2", "C3", "C4", "C5", "L3", "sigma", "h1", "h2"})
    EXPECT_TRUE(j["constants"][k].is_number()) << k;
  const auto& s = j["sampling"];
  for (const char* k : {"T1_star", "T2_star", "T_star", "theta_limit", "empirical_limit",
                        "empirical_limit_over_T_star", "theta_limit_over_T_star"})
    EXPECT_TRUE(s[k].is_number()) << k;
  EXPECT_DOUBLE_EQ(s["T_star"].get<double>(),
                   std::min(s["T1_star"].get<double>(), s["T2_star"].get<double>()));
  EXPECT_NEAR(s["empirical_limit_over_T_star"].get<double>(),
              s["empirical_limit"].get<double>() / s["T_star"].get<double>(), 1e-6 * s["empirical_limit_over_T_star"].get<double>());
  EXPECT_LT(s["empirical_limit"].get<double>(), s["theta_limit"].get<double>());
  EXPECT_TRUE(j["kexp"].contains("M0"));
  EXPECT_TRUE(j["kexp"]["C3"].is_number());
}

TEST(AnalyzeCli, FailedSpanningTreeIsReportedWithExitZero) {
  TempDir dir;
  const auto file = dir.path() / "cut.yaml";
  {
    std::ifstream in(std::string(COTRACK_SOURCE_DIR) + "/scenarios/paper.yaml");
    std::string text((std::istreambuf_iterator<char>(in)), {});
    text.replace(text.find("    - [0, 1, 1]\n"), 16, "");  // nobody hears the leader now
    std::ofstream(file) << text;
  }
  const CommandResult r = run_command("analyze --no-empirical " + file.string() + " --json " + (dir.path() / "r.json").string());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("FAIL"), std::string::npos);
  const nlohmann::json j = read_json(dir.path() / "r.json");
  EXPECT_FALSE(j["assumptions"]["spanning_tree"]["pass"].get<bool>());
  EXPECT_EQ(j["assumptions"]["spanning_tree"]["unreachable"].size(), 4u);
  EXPECT_FALSE(j.contains("constants"));
  // `run` still refuses it, with exit status 2.
  EXPECT_EQ(run_command("run " + file.string() + " --out " + (dir.path() / "o").string()).status, 2);
}

TEST(AnalyzeCli, SweepPeriodWritesSamplingCsv) {
  TempDir dir;
  const CommandResult r = run_command("analyze --no-empirical --sweep-period 0.05:3:6 --out " + dir.path().string());
  ASSERT_EQ(r.status, 0) << r.output;
  std::ifstream in(dir.path() / "sampling.csv");
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "period,final_error,max_error,converged");
  int rows = 0, converged = 0;
  while (std::getline(in, line)) {
    ++rows;
    converged += line.back() == '1';
  }
  EXPECT_EQ(rows, 6);
  EXPECT_GE(converged, 1);  // 0.05 s converges
  EXPECT_LT(converged, 6);  // 3 s is beyond the θ-limit
  EXPECT_TRUE(std::filesystem::exists(dir.path() / "sampling.json"));
  EXPECT_EQ(run_command("analyze --sweep-period 1:0.5:3").status, 2);
}

TEST(RunCli, LyapunovCsvAndChecksInTheSummary) {
  TempDir dir;
  const auto out = dir.path() / "run";
  const CommandResult r = run_command("run --lyapunov --set controller.law=continuous --set simulation.t_final=20 --out " + out.string());
  ASSERT_EQ(r.status, 0) << r.output;
  std::ifstream in(out / "lyapunov.csv");
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header, "t,V0,V1,W1,W3,Omega,norm,kexp_bound");
  const nlohmann::json s = read_json(out / "summary.json");
  EXPECT_EQ(s["violations"].get<int>(), 0);
  EXPECT_GT(s["lyapunov"]["comparisons"].get<int>(), 0);
  EXPECT_GT(s["lyapunov"]["omega_nonincreasing"]["comparisons"].get<int>(), 0);
  EXPECT_TRUE(s["lyapunov"]["omega_nonincreasing"]["applies"].get<bool>());
  EXPECT_LT(s["lyapunov"]["omega_nonincreasing"]["worst_margin"].get<double>(), 0.0);
}

TEST(RunCli, PaperScenarioSummaryMeetsTheFormationTarget) {
  TempDir dir;
  const CommandResult r = run_command("run --out " + (dir.path() / "paper").string());
  ASSERT_EQ(r.status, 0) << r.output;
  const nlohmann::json s = read_json(dir.path() / "paper" / "summary.json");
  EXPECT_EQ(s["law"], "sampled");
  EXPECT_EQ(s["engine"], "simulator");
  EXPECT_EQ(s["scenario"], "paper");
  EXPECT_EQ(s["num_robots"], 4);
  EXPECT_EQ(s["t_final_s"].get<double>(), 100.0);
  EXPECT_LT(s["final_max_error"].get<double>(), 1e-4);
  EXPECT_GT(s["decay_rate_per_s"].get<double>(), 0.0);
  EXPECT_TRUE(s["settling_time_s"].is_number());
  EXPECT_EQ(s["settling_threshold"].get<double>(), 1e-3);
  EXPECT_EQ(s["offsets"].size(), 4u);
  EXPECT_EQ(s["final_errors"].size(), 4u);
}

}  // namespace
}  // namespace cotrack::testing
