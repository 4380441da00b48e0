// The scenarios of scenarios/ beyond the paper's (issue 19 §6: the hexagon, the line on a figure
// eight, the tree with a long chain, the wide offsets), end to end through the
// command line: run, analyze, sweep, compare and plot each terminate with the exit status
// their --help documents (0 ok, 1 diverged, 2 bad input; never an internal error or a
// signal), and their outputs agree with each other:
// - diverged ⇔ the bound is exceeded: a run that did not diverge keeps every output time to
//   t_final with E ≤ simulation.divergence_bound; one that diverged stops before t_final, its
//   kept outputs within the bound, and the same run with the bound out of reach shows E above
//   it from diverged_at_s on (within one output period), never before;
// - the settling time is the threshold crossing in errors.csv: the start of the last stretch
//   of output times with E < settling_threshold, E recomputed from errors.csv's columns;
// - analyze's assumptions hold, its empirical limit converges and its failing period does not
//   when `cotrack run` runs them; sweep and compare rows are those of `cotrack run` at the same
//   period and law; settled ⇔ final error below the threshold in every table.
// Every scenario is run at its full horizon (each run takes well under a second); the
// figures skip the GIF.

#include <gtest/gtest.h>

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "cli/cli_support.hpp"
#include "cotrack/model/error_coordinates.hpp"
#include "support/csv_files.hpp"
#include "support/text_files.hpp"

namespace {

namespace fs = std::filesystem;
using cotrack::testing::CommandResult;
using cotrack::testing::run_command;
using cotrack::testing::csv_column;
using cotrack::testing::csv_rows;
using cotrack::testing::read_json;
using cotrack::testing::slurp;
using cotrack::testing::TempDir;
using json = nlohmann::json;



/// A double as --set text that reads back as the same double.
std::string exact(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.17g", v);
  return buffer;
}

double number(const std::string& text) {
  if (text == "nan") return std::nan("");
  if (text == "inf") return HUGE_VAL;
  double v = 0;
  const auto r = std::from_chars(text.data(), text.data() + text.size(), v);
  EXPECT_TRUE(r.ec == std::errc() && r.ptr == text.data() + text.size()) << "not a number: '" << text << "'";
  return v;
}

/// E(t_j) = max_i ‖(ex, ey, etheta)_i‖ of errors.csv, by output time in file order.
std::vector<std::pair<double, double>> max_errors(const fs::path& errors_csv) {
  const auto rows = csv_rows(errors_csv);
  EXPECT_EQ(rows.at(0), (std::vector<std::string>{"t", "robot", "ex", "ey", "etheta", "xbar", "ybar", "thetabar"}));
  std::vector<std::pair<double, double>> out;
  for (std::size_t r = 1; r < rows.size(); ++r) {
    const double t = number(rows[r][0]);
    const double e = cotrack::formation_error_norm({number(rows[r][2]), number(rows[r][3]), number(rows[r][4])});
    if (out.empty() || out.back().first != t) out.emplace_back(t, e);
    else if (!(e <= out.back().second)) out.back().second = e;  // a NaN stays
  }
  return out;
}

/// The documented settling time: the start of the last stretch of E < threshold, if E ends below it.
std::optional<double> settling_of(const std::vector<std::pair<double, double>>& e, double threshold) {
  if (e.empty() || !(e.back().second < threshold)) return std::nullopt;
  std::size_t first = e.size() - 1;
  while (first > 0 && e[first - 1].second < threshold) --first;
  return e[first].first;
}

/// A command's status is one of those its --help documents, and no internal error or signal.
void expect_documented(const CommandResult& r, std::initializer_list<int> allowed, const std::string& what) {
  EXPECT_NE(std::find(allowed.begin(), allowed.end(), r.status), allowed.end())
      << what << ": exit " << r.status << "\n" << r.output;
  EXPECT_EQ(r.output.find("internal error"), std::string::npos) << what << "\n" << r.output;
}

/// cotrack run's outputs agree with each other; returns summary.json.
json check_run(const fs::path& out, const CommandResult& r, double t_final_asked, double bound = 1e6) {
  expect_documented(r, {0, 1}, "run " + out.string());
  const json s = read_json(out / "summary.json");
  const bool diverged = s["diverged"].get<bool>();
  EXPECT_EQ(r.status, diverged ? 1 : 0) << r.output;
  const auto e = max_errors(out / "errors.csv");
  EXPECT_FALSE(e.empty());
  for (const auto& [t, v] : e) EXPECT_TRUE(v <= bound) << "E(" << t << ") = " << v << " kept beyond the bound " << bound;
  EXPECT_EQ(s["final_max_error"].get<double>(), e.back().second);
  EXPECT_EQ(s["t_final_s"].get<double>(), e.back().first);
  if (diverged) {
    EXPECT_TRUE(s["diverged_at_s"].is_number()) << s.dump();
    EXPECT_GT(s["diverged_at_s"].get<double>(), e.back().first);
    EXPECT_LT(e.back().first, t_final_asked);
    EXPECT_TRUE(s["settling_time_s"].is_null());
  } else {
    EXPECT_FALSE(s.contains("diverged_at_s"));
    // The grid ends at t_final, or at the last sampling instant before it when the grid is
    // the sampling grid (output_period = T0 not dividing t_final).
    EXPECT_LE(e.back().first, t_final_asked);
    EXPECT_GT(e.back().first, t_final_asked - s["period_s"].get<double>() - 1e-9);
    const std::optional<double> settled = settling_of(e, s["settling_threshold"].get<double>());
    if (settled) {
      EXPECT_TRUE(s["settling_time_s"].is_number()) << s.dump();
      if (s["settling_time_s"].is_number()) {
        EXPECT_EQ(s["settling_time_s"].get<double>(), *settled);
      }
    } else {
      EXPECT_TRUE(s["settling_time_s"].is_null()) << s.dump();
    }
  }
  return s;
}

struct Case {
  const char* file;
  double t_final;   ///< the scenario's
  double period;    ///< the scenario's T0
  const char* sets = "";  ///< --set options for every command
};

class ScenarioEndToEnd : public ::testing::TestWithParam<Case> {};

TEST_P(ScenarioEndToEnd, EveryCommandTerminatesAndTheOutputsAgree) {
  const Case c = GetParam();
  // The file and its --sets, as every command below reads it.
  const std::string scenario = std::string(COTRACK_SOURCE_DIR) + "/scenarios/" + c.file + c.sets;
  TempDir tmp;
  const fs::path& d = tmp.path();
  auto at_period = [](double p) {
    const std::string text = exact(p);
    return " --set controller.period=" + text + " --set simulation.output_period=" + text;
  };

  // ---- run, as the file is: converges, settles below its own threshold.
  const fs::path run_dir = d / "run";
  const json run = check_run(run_dir, run_command("run " + scenario + " --out " + run_dir.string()), c.t_final);
  EXPECT_FALSE(run["diverged"].get<bool>());
  EXPECT_TRUE(run["settling_time_s"].is_number()) << run.dump();
  const double threshold = run["settling_threshold"].get<double>();

  // ---- analyze: the assumptions hold; the limits bracket what `cotrack run` does.
  const fs::path report = d / "analyze.json";
  const CommandResult a = run_command("analyze " + scenario + " --json " + report.string());
  expect_documented(a, {0}, "analyze");
  const json j = read_json(report);
  for (const char* key : {"M", "omega_bar", "mu", "spanning_tree"})
    EXPECT_TRUE(j["assumptions"][key]["pass"].get<bool>()) << key << ": " << j["assumptions"][key].dump();
  const json& sampling = j["sampling"];
  const double theta_limit = sampling["theta_limit"].get<double>();
  EXPECT_GT(theta_limit, c.period);
  ASSERT_TRUE(sampling.contains("empirical_limit")) << sampling.dump();
  const double limit = sampling["empirical_limit"].get<double>(), failing = sampling["empirical_failing"].get<double>();
  EXPECT_LT(limit, failing);
  EXPECT_LT(failing, theta_limit);
  {  // the criterion: not diverged and E(t_final) < threshold — met at the limit, not at the failing period
    const fs::path ok = d / "at-limit", bad = d / "at-failing";
    const json s_ok = check_run(ok, run_command("run " + scenario + at_period(limit) + " --out " + ok.string()), c.t_final);
    EXPECT_FALSE(s_ok["diverged"].get<bool>());
    EXPECT_LT(s_ok["final_max_error"].get<double>(), threshold);
    const json s_bad = check_run(bad, run_command("run " + scenario + at_period(failing) + " --out " + bad.string()), c.t_final);
    EXPECT_TRUE(s_bad["diverged"].get<bool>() || !(s_bad["final_max_error"].get<double>() < threshold)) << s_bad.dump();
  }

  // ---- divergence below the θ-limit: diverged ⇔ E exceeds simulation.divergence_bound.
  {
    const double between = 0.5 * (failing + theta_limit);
    const std::string low_bound = " --set simulation.divergence_bound=100";
    const fs::path div = d / "diverged", free = d / "unbounded";
    const json s = check_run(div, run_command("run " + scenario + at_period(between) + low_bound + " --out " + div.string()),
                             c.t_final, 100.0);
    ASSERT_TRUE(s["diverged"].get<bool>()) << "T0 = " << between << ": " << s.dump();
    EXPECT_NE(s["diverged_reason"].get<std::string>().find("exceeded simulation.divergence_bound = 100 "),
              std::string::npos)
        << s["diverged_reason"];
    const double at = s["diverged_at_s"].get<double>();
    // The same run with the bound out of reach: E stays within 100 before `at` and exceeds it
    // at an output time within one period from `at` on.
    const CommandResult r = run_command("run " + scenario + at_period(between) +
                                        " --set simulation.divergence_bound=1e300 --out " + free.string());
    expect_documented(r, {0, 1}, "run unbounded");
    std::optional<double> first_above;
    for (const auto& [t, e] : max_errors(free / "errors.csv")) {
      if (t < at) {
        EXPECT_LE(e, 100.0) << "t = " << t;
      }
      if (!(e <= 100.0) && !first_above) first_above = t;
    }
    ASSERT_TRUE(first_above.has_value());
    EXPECT_GE(*first_above, at);
    EXPECT_LE(*first_above, at + between * (1 + 1e-12));
  }

  // ---- sweep over T0: its rows are cotrack run's; settled ⇔ below the threshold; diverged ⇔ nan.
  {
    const fs::path out = d / "sweep.csv";
    const std::string grid = exact(c.period) + ":" + exact(theta_limit * 0.99) + ":4";
    const CommandResult r = run_command("sweep " + scenario + " --param controller.period=" + grid + " --out " + out.string());
    expect_documented(r, {0}, "sweep");
    const auto rows = csv_rows(out);
    ASSERT_EQ(rows.size(), 5u);
    const auto& h = rows[0];
    bool some_diverged = false;
    for (std::size_t k = 1; k < rows.size(); ++k) {
      const double final_error = number(rows[k][csv_column(h, "final_error")]);
      const bool diverged = rows[k][csv_column(h, "diverged")] == "1";
      some_diverged |= diverged;
      EXPECT_EQ(number(rows[k][csv_column(h, "threshold")]), threshold);
      EXPECT_EQ(diverged, std::isnan(final_error)) << rows[k][csv_column(h, "final_error")];
      EXPECT_EQ(!rows[k][csv_column(h, "settling_time")].empty(), !diverged && final_error < threshold);
    }
    EXPECT_TRUE(some_diverged);  // 0.99 of the θ-limit is past the empirical limit of every scenario here
    // The first point is the scenario's own period: exactly cotrack run's numbers.
    EXPECT_EQ(number(rows[1][csv_column(h, "controller.period")]), c.period);
    EXPECT_EQ(number(rows[1][csv_column(h, "final_error")]), run["final_max_error"].get<double>());
    EXPECT_EQ(number(rows[1][csv_column(h, "settling_time")]), run["settling_time_s"].get<double>());
  }

  // ---- compare: the sampled row is cotrack run's; settled ⇔ below the threshold.
  {
    const fs::path out = d / "compare";
    const CommandResult r = run_command("compare " + scenario + " --out " + out.string());
    expect_documented(r, {0, 1}, "compare");
    const auto rows = csv_rows(out / "compare.csv");
    ASSERT_EQ(rows.size(), 5u);
    const auto& h = rows[0];
    bool any_diverged = false;
    for (std::size_t k = 1; k < rows.size(); ++k) {
      const bool diverged = rows[k][csv_column(h, "diverged")] == "1";
      any_diverged |= diverged;
      for (const auto& [err, settle] : {std::pair{"final_error", "settling_time_s"},
                                        std::pair{"final_error_mod2pi", "settling_time_mod2pi_s"}}) {
        const double e = number(rows[k][csv_column(h, err)]);
        EXPECT_EQ(!rows[k][csv_column(h, settle)].empty(), !diverged && e < threshold) << rows[k][0] << " " << err;
      }
      if (rows[k][0] == "sampled") {
        EXPECT_EQ(number(rows[k][csv_column(h, "final_error")]), run["final_max_error"].get<double>());
        EXPECT_EQ(number(rows[k][csv_column(h, "settling_time_s")]), run["settling_time_s"].get<double>());
      }
    }
    EXPECT_EQ(r.status, any_diverged ? 1 : 0) << r.output;
    EXPECT_NE(r.output.find("the same for every law"), std::string::npos) << r.output;
  }

  // ---- plot: the run's figures.
  {
    const CommandResult r = run_command("plot " + run_dir.string() + " --no-gif --formats png");
    expect_documented(r, {0}, "plot");
    EXPECT_TRUE(fs::exists(run_dir / "formation.png")) << r.output;
    EXPECT_TRUE(fs::exists(run_dir / "errors.png")) << r.output;
  }

  // ---- bad input: exit 2, one line naming the key, nothing written.
  {
    const fs::path out = d / "bad";
    const CommandResult r = run_command("run " + scenario + " --set period=0.1 --out " + out.string());
    expect_documented(r, {2}, "run --set period");
    EXPECT_NE(r.output.find("(did you mean controller.period?)"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(out));
  }
}

INSTANTIATE_TEST_SUITE_P(Scenarios, ScenarioEndToEnd,
                         ::testing::Values(Case{"line-figure-eight.yaml", 60, 0.05}, Case{"tree-long-chain.yaml", 80, 0.04},
                                           Case{"wide-offsets.yaml", 60, 0.05},
                                           // Its error levels off near 3e-3 m, above the default 1e-3
                                           // (tests/cli/divergence_cli_test.cpp): 1 % of its 3 m.
                                           Case{"hexagon.yaml", 150, 0.05, " --set 'analysis.threshold={relative: 0.01}'"}),
                         [](const auto& info) {
                           std::string name = info.param.file;
                           name = name.substr(0, name.find('.'));
                           for (char& ch : name)
                             if (ch == '-') ch = '_';
                           return name;
                         });

}  // namespace
