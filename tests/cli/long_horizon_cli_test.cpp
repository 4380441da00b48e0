// The paper scenario far beyond its 100 s: to 10^4 s with `cotrack run` and 10^5 s with the
// fleet engine. The error ends at the rounding floor, nothing becomes NaN, headings stay
// unwrapped and grow like ∫ω0, and `run` streams its outputs (its memory does not grow).

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "cli/cli_support.hpp"
#include "support/child_process.hpp"
#include "support/text_files.hpp"

namespace {

namespace fs = std::filesystem;
using cotrack::testing::ChildLimits;
using cotrack::testing::ChildResult;
using cotrack::testing::run_child;
using cotrack::testing::TempDir;

double json_number(const std::string& json, const std::string& key) {
  const std::size_t at = json.find("\"" + key + "\": ");
  if (at == std::string::npos) return NAN;
  return std::stod(json.substr(at + key.size() + 4));
}

std::vector<double> csv_numbers(const std::string& line) {
  std::vector<double> f;
  for (std::size_t a = 0; a <= line.size();) {
    const std::size_t b = std::min(line.find(',', a), line.size());
    f.push_back(std::stod(line.substr(a, b - a)));
    a = b + 1;
  }
  return f;
}

TEST(LongHorizonCli, RunToTenThousandSeconds) {
  TempDir tmp;
  const fs::path out = tmp.path() / "out";
  ChildLimits limits;
  limits.timeout_s = 120;
  const ChildResult r = run_child({COTRACK_CLI, "run", "--set", "simulation.t_final=1e4", "--set",
                                   "simulation.output_period=10", "--out", out.string()},
                                  limits);
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string summary = cotrack::testing::slurp(out / "summary.json");
  EXPECT_LT(json_number(summary, "final_max_error"), 1e-12);
  const std::string trajectory = cotrack::testing::slurp(out / "trajectory.csv");
  EXPECT_EQ(trajectory.find("nan"), std::string::npos);
  EXPECT_EQ(trajectory.find("inf"), std::string::npos);
  // The last rows: θ0(10^4) = ∫_0^t ω0 = 0.8t − (√(400t + 800) − √800)/200, unwrapped, and
  // every follower's heading on the leader's (errors at the rounding floor; a wrapped heading
  // would be 2π off).
  const double t = 1e4;
  const double theta = 0.8 * t - (std::sqrt(400 * t + 800) - std::sqrt(800.0)) / 200;
  int rows = 0;
  for (const std::string& l : cotrack::testing::lines_of(trajectory)) {
    if (l.rfind("10000,", 0) != 0) continue;
    const std::vector<double> f = csv_numbers(l);  // t,robot,x,y,theta,v,omega
    ASSERT_EQ(f.size(), 7u) << l;
    EXPECT_NEAR(f[4], theta, (f[1] == 0 ? 1e-12 : 1e-11) * theta) << l;
    ++rows;
  }
  EXPECT_EQ(rows, 5);
  if (!cotrack::testing::kSanitized) {
    EXPECT_LT(r.max_rss_kb, 64 * 1024);  // streamed: 10 MB here, as at 100 s
  }
}

TEST(LongHorizonCli, FleetToTenToTheFiveSeconds) {
  TempDir tmp;
  const fs::path out = tmp.path() / "out";
  ChildLimits limits;
  limits.timeout_s = 120;
  const ChildResult r =
      run_child({COTRACK_CLI, "fleet", "--set", "simulation.t_final=1e5", "--threads", "1", "--out", out.string()}, limits);
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string summary = cotrack::testing::slurp(out / "summary.json");
  EXPECT_EQ(summary.find("\"diverged\": true"), std::string::npos);
  EXPECT_LT(json_number(summary, "final_max_error"), 1e-12);
  EXPECT_EQ(json_number(summary, "t_final_s"), 1e5);
}

}  // namespace
