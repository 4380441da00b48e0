// `cotrack compare` end to end: its rows are the individual `cotrack run`s, the same drawn
// initial states for every law, and bad input (laws, gains) exits 2 naming the key.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "cli/cli_support.hpp"
#include "support/text_files.hpp"

namespace {

namespace fs = std::filesystem;
using cotrack::testing::lines_of;
using cotrack::testing::run_command;
using cotrack::testing::slurp;
using cotrack::testing::TempDir;

std::vector<std::string> fields(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string f;
  while (std::getline(ss, f, ',')) out.push_back(f);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

/// compare.csv as maps column -> value, one per row.
std::vector<std::map<std::string, std::string>> table(const fs::path& csv) {
  const std::vector<std::string> lines = lines_of(slurp(csv));
  const std::vector<std::string> head = fields(lines.at(0));
  std::vector<std::map<std::string, std::string>> rows;
  for (std::size_t i = 1; i < lines.size(); ++i) {
    if (lines[i].empty()) continue;
    const std::vector<std::string> f = fields(lines[i]);
    EXPECT_EQ(f.size(), head.size()) << lines[i];
    std::map<std::string, std::string> row;
    for (std::size_t c = 0; c < head.size() && c < f.size(); ++c) row[head[c]] = f[c];
    rows.push_back(row);
  }
  return rows;
}

const std::string kShort = "--set simulation.t_final=12 --set controller.ky=0.36 --set controller.ktheta=1.2";

TEST(CompareCli, RowsAreTheIndividualRuns) {
  TempDir tmp;
  const auto c = run_command("compare --laws sampled,continuous,kanayama,naive-hold " + kShort + " --out " +
                             (tmp.path() / "cmp").string());
  ASSERT_EQ(c.status, 0) << c.output;
  EXPECT_NE(c.output.find("kanayama"), std::string::npos) << c.output;
  const auto rows = table(tmp.path() / "cmp" / "compare.csv");
  ASSERT_EQ(rows.size(), 4u);
  const std::vector<std::string> laws = {"sampled", "continuous", "kanayama", "naive-hold"};
  for (std::size_t l = 0; l < laws.size(); ++l) {
    const auto& row = rows[l];
    EXPECT_EQ(row.at("law"), laws[l]);
    const fs::path out = tmp.path() / laws[l];
    const auto r = run_command("run --set controller.law=" + laws[l] + " " + kShort + " --out " + out.string());
    ASSERT_EQ(r.status, 0) << r.output;
    const nlohmann::json s = nlohmann::json::parse(slurp(out / "summary.json"));
    // Printed with 17 significant digits: the same doubles.
    EXPECT_EQ(std::stod(row.at("final_error")), s["final_max_error"].get<double>()) << laws[l];
    EXPECT_EQ(std::stod(row.at("peak_error")), s["peak_max_error"].get<double>()) << laws[l];
    if (s["settling_time_s"].is_null()) EXPECT_EQ(row.at("settling_time_s"), "") << laws[l];
    else EXPECT_EQ(std::stod(row.at("settling_time_s")), s["settling_time_s"].get<double>()) << laws[l];
    // (C2): every message the run put on the network, per robot per second; inf if continuous.
    if (laws[l] == "continuous") {
      EXPECT_EQ(row.at("messages_per_robot_s"), "inf");
    } else {
      const double sent = s["network"]["total"]["sent"].get<double>();
      EXPECT_EQ(std::stod(row.at("messages_per_robot_s")), sent / (4 * 12.0)) << laws[l];
    }
  }
  // The paper's law sends on its 6 edges at every T0 = 0.04 s (6/4 per robot); Kanayama's
  // leader sends one message per robot (301 samples in 12 s).
  EXPECT_EQ(std::stod(rows[0].at("messages_per_robot_s")), 6 * 301 / 48.0);
  EXPECT_EQ(std::stod(rows[2].at("messages_per_robot_s")), 4 * 301 / 48.0);
  EXPECT_EQ(std::stod(rows[2].at("leader_messages_per_robot_s")), 4 * 301 / 48.0);
  // curves.csv: one E(t) per law at every output time (301 of them).
  EXPECT_EQ(lines_of(slurp(tmp.path() / "cmp" / "curves.csv")).size(), 1 + 4 * 301u);
}

TEST(CompareCli, EveryLawStartsFromTheSameDrawnStates) {
  TempDir tmp;
  const auto c = run_command("compare --laws sampled,kanayama --runs 2 --initial random:2 --seed 7 " + kShort +
                             " --set simulation.t_final=0.4 --out " + (tmp.path() / "mc").string());
  ASSERT_EQ(c.status, 0) << c.output;
  const auto rows = table(tmp.path() / "mc" / "compare.csv");
  ASSERT_EQ(rows.size(), 4u);
  // curves.csv at t = 0: the same E(0) for both laws of a run, different between runs.
  std::map<std::string, std::string> e0;
  for (const std::string& line : lines_of(slurp(tmp.path() / "mc" / "curves.csv"))) {
    const auto f = fields(line);
    if (f.size() == 5 && f[2] == "0") e0[f[0] + "/" + f[1]] = f[3];
  }
  ASSERT_EQ(e0.size(), 4u);
  EXPECT_EQ(e0["sampled/0"], e0["kanayama/0"]);
  EXPECT_EQ(e0["sampled/1"], e0["kanayama/1"]);
  EXPECT_NE(e0["sampled/0"], e0["sampled/1"]);
  EXPECT_EQ(rows[0].at("seed"), rows[2].at("seed"));
}

TEST(CompareCli, BadLawsAndGainsExit2NamingTheKey) {
  TempDir tmp;
  const fs::path out = tmp.path() / "bad";
  auto r = run_command("compare --laws sampled,kanayma --out " + out.string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("--laws"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("kanayma"), std::string::npos) << r.output;
  r = run_command("compare --laws sampled,,kanayama --out " + out.string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("--laws"), std::string::npos) << r.output;
  r = run_command("compare --laws sampled,sampled --out " + out.string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("listed twice"), std::string::npos) << r.output;
  r = run_command("compare --set controller.kx=-1 --out " + out.string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("controller.kx"), std::string::npos) << r.output;
  r = run_command("run --set controller.law=kanayama --set controller.ktheta=0 --out " + out.string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("controller.ktheta"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out)) << "nothing half-written";
}

TEST(CompareCli, FleetAndAnalyzeRefuseKanayamaNamingTheLaw) {
  TempDir tmp;
  auto r = run_command("fleet --set controller.law=kanayama --out " + (tmp.path() / "f").string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("controller.law"), std::string::npos) << r.output;
  r = run_command("analyze --set controller.law=kanayama --no-empirical");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("controller.law"), std::string::npos) << r.output;
  r = run_command("run --lyapunov --set controller.law=kanayama --out " + (tmp.path() / "l").string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("controller.law"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(tmp.path() / "l"));
}

}  // namespace

namespace {

TEST(TriggerCli, FleetAndAnalyzeRefuseATriggerNamingIt) {
  cotrack::testing::TempDir tmp;
  const std::string t = " --set 'controller.trigger={rule: threshold, c0: 0.01}'";
  auto r = cotrack::testing::run_command("fleet" + t + " --out " + (tmp.path() / "f").string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("controller.trigger"), std::string::npos) << r.output;
  r = cotrack::testing::run_command("analyze --no-empirical" + t);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("controller.trigger"), std::string::npos) << r.output;
  // `cotrack run` runs it and reports the broadcasts in summary.json.
  r = cotrack::testing::run_command("run --set simulation.t_final=2" + t + " --out " + (tmp.path() / "r").string());
  ASSERT_EQ(r.status, 0) << r.output;
  const nlohmann::json s = nlohmann::json::parse(cotrack::testing::slurp(tmp.path() / "r" / "summary.json"));
  const auto& tr = s["network"]["trigger"];
  EXPECT_EQ(tr["broadcasts"].get<int>() + tr["suppressed"].get<int>(), 4 * 51);
  EXPECT_EQ(tr["robots"].size(), 4u);
}

}  // namespace

namespace {

TEST(CompareCli, DrawsTheInitialStatesOfSweepsRuns) {
  // Kanayama's law runs on the general simulator in both commands, so run r of compare and
  // run r of sweep (same --seed, --initial) are the same simulation: the same bits.
  cotrack::testing::TempDir tmp;
  const std::string common = " --runs 2 --initial random:2 --seed 5 --set controller.law=kanayama "
                             "--set controller.ky=0.36 --set controller.ktheta=1.2 --set simulation.t_final=3";
  auto r = cotrack::testing::run_command("sweep" + common + " --threads 1 --out " + (tmp.path() / "s.csv").string());
  ASSERT_EQ(r.status, 0) << r.output;
  r = cotrack::testing::run_command("compare --laws kanayama" + common + " --out " + (tmp.path() / "c").string());
  ASSERT_EQ(r.status, 0) << r.output;
  const auto sweep_rows = cotrack::testing::lines_of(cotrack::testing::slurp(tmp.path() / "s.csv"));
  const auto compare_rows = table(tmp.path() / "c" / "compare.csv");
  ASSERT_EQ(compare_rows.size(), 2u);
  for (std::size_t k = 0; k < 2; ++k) {
    const auto f = fields(sweep_rows.at(k + 1));  // run,seed,final_error,...
    EXPECT_EQ(compare_rows[k].at("seed"), f.at(1)) << k;
    EXPECT_EQ(compare_rows[k].at("final_error"), f.at(2)) << k;
  }
}

}  // namespace
