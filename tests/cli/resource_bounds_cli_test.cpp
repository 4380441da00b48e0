// Requests that would fill the disk or the memory, or run for hours: the command line says
// what they would cost and refuses them (exit 2, one line naming the key or option to
// change) unless --force; a run stopped by Ctrl-C, a full disk (a file size limit set in
// the child) and an unwritable --out leave no half-written output. Every wait is bounded.

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "cli/cli_support.hpp"
#include "support/child_process.hpp"
#include "support/text_files.hpp"

namespace {

namespace fs = std::filesystem;
using cotrack::testing::ChildLimits;
using cotrack::testing::ChildResult;
using cotrack::testing::run_cotrack;
using cotrack::testing::TempDir;

std::vector<std::string> entries(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

::testing::AssertionResult one_line_with(const std::string& err, const std::vector<std::string>& fragments) {
  if (std::count(err.begin(), err.end(), '\n') != 1 || err.rfind("cotrack: error: ", 0) != 0)
    return ::testing::AssertionFailure() << "expected one 'cotrack: error:' line, got:\n" << err;
  for (const std::string& f : fragments)
    if (err.find(f) == std::string::npos) return ::testing::AssertionFailure() << "'" << f << "' not in: " << err;
  return ::testing::AssertionSuccess();
}


TEST(ResourceBoundsCli, OutputPeriodOfANanosecondOverAMillionSeconds) {
  TempDir tmp;
  const fs::path out = tmp.path() / "out";
  const ChildResult r = run_cotrack({"run", "--set", "simulation.t_final=1e6", "--set", "simulation.output_period=1e-9",
                             "--out", out.string()});
  EXPECT_EQ(r.status, 2);
  // 10^15 output times x 9 rows: about 9e15 rows and 1e18 bytes.
  EXPECT_TRUE(one_line_with(r.err, {"simulation.output_period: ", "would write 9e+15 rows", "EB", "--force"}));
  EXPECT_LT(r.elapsed_s, 5.0);
  EXPECT_TRUE(entries(tmp.path()).empty());
}

TEST(ResourceBoundsCli, TenBillionRobots) {
  TempDir tmp;
  const fs::path out = tmp.path() / "out";
  const ChildResult r = run_cotrack({"fleet", "--robots", "10000000000", "--out", out.string()});
  EXPECT_EQ(r.status, 2);
  EXPECT_TRUE(one_line_with(r.err, {"--robots: ", "would allocate about", "TB", "1e+10 robots", "--force"}));
  EXPECT_LT(r.elapsed_s, 5.0);
  EXPECT_TRUE(entries(tmp.path()).empty());
  // Even with --force, more robots than 32-bit ids can number are refused, not wrapped.
  const ChildResult forced = run_cotrack({"fleet", "--robots", "10000000000", "--force", "--out", out.string()});
  EXPECT_EQ(forced.status, 2);
  EXPECT_TRUE(one_line_with(forced.err, {"--robots: ", "at most 2147483647"}));
}

TEST(ResourceBoundsCli, TheMemoryEstimateIsTheEngines) {
  // The up-front estimate against what the engine reports having allocated.
  TempDir tmp;
  const fs::path out = tmp.path() / "out";
  const ChildResult r = run_cotrack({"fleet", "--robots", "2000000", "--set", "simulation.t_final=0.04", "--threads", "1",
                             "--out", out.string()});
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string line = r.err.substr(0, r.err.find('\n'));
  ASSERT_NE(line.find("cotrack: fleet: 2000000 robots"), std::string::npos) << r.err;
  const std::size_t at = line.find("about ", line.find("intervals")) + 6;
  const double estimate_mb = std::stod(line.substr(at));
  ASSERT_NE(line.find(" MB of memory"), std::string::npos) << line;
  const std::string summary = cotrack::testing::slurp(out / "summary.json");
  const std::size_t key = summary.find("\"engine_bytes\": ");
  ASSERT_NE(key, std::string::npos);
  const double engine_mb = std::stod(summary.substr(key + 16)) / 1e6;
  EXPECT_GT(estimate_mb, engine_mb);      // the estimate covers the engine's arrays
  EXPECT_LT(estimate_mb, 3 * engine_mb);  // and is not wildly above them
}

TEST(ResourceBoundsCli, ATrillionSweepRuns) {
  TempDir tmp;
  const fs::path out = tmp.path() / "mc.csv";
  const ChildResult r = run_cotrack({"sweep", "--runs", "1000000000000", "--out", out.string()});
  EXPECT_EQ(r.status, 2);
  EXPECT_TRUE(one_line_with(r.err, {"--runs: ", "would do 1e+12 runs", "--shard", "--force"}));
  EXPECT_LT(r.elapsed_s, 5.0);
  EXPECT_FALSE(fs::exists(out));
  // The grid counts too: 10^4 x 10^4 points.
  const ChildResult grid = run_cotrack({"sweep", "--param", "controller.kv=1:2:10000", "--param", "controller.komega=1:2:10000",
                                "--out", out.string()});
  EXPECT_EQ(grid.status, 2);
  EXPECT_TRUE(one_line_with(grid.err, {"would do 1e+08 runs"}));
  EXPECT_LT(grid.elapsed_s, 5.0);
}

TEST(ResourceBoundsCli, AMillionRunsPerShardIsTheLimit) {
  TempDir tmp;
  const fs::path out = tmp.path() / "mc.csv";
  const ChildResult r = run_cotrack({"sweep", "--runs", "8000000", "--shard", "0/4", "--out", out.string()});
  EXPECT_EQ(r.status, 2);
  EXPECT_TRUE(one_line_with(r.err, {"would do 2000000 runs (its shard)"}));
}

TEST(ResourceBoundsCli, APeriodSweepOfABillionPoints) {
  TempDir tmp;
  const ChildResult r = run_cotrack({"analyze", "--no-empirical", "--sweep-period", "0.01:1:1000000000", "--out",
                             (tmp.path() / "out").string()});
  EXPECT_EQ(r.status, 2);
  EXPECT_TRUE(one_line_with(r.err, {"--sweep-period: ", "1000000000 simulations", "--force"}));
  EXPECT_LT(r.elapsed_s, 5.0);
  EXPECT_TRUE(entries(tmp.path()).empty());
}

TEST(ResourceBoundsCli, TenToTheNineSamplesAreRefusedNamingThePeriod) {
  TempDir tmp;
  const ChildResult r = run_cotrack({"run", "--set", "controller.period=1e-7", "--out", (tmp.path() / "out").string()});
  EXPECT_EQ(r.status, 2);
  EXPECT_TRUE(one_line_with(r.err, {"controller.period: ", "4e+09 robot-samples", "--force"}));
  EXPECT_LT(r.elapsed_s, 5.0);
  EXPECT_TRUE(entries(tmp.path()).empty());
}

TEST(ResourceBoundsCli, ForcedThenInterruptedRunLeavesNothing) {
  TempDir tmp;
  const fs::path out = tmp.path() / "out";
  ChildLimits limits;
  limits.timeout_s = 30;
  limits.send_sigint_after_ms = 1500;
  const ChildResult r = run_cotrack({"run", "--force", "--set", "controller.period=1e-7", "--out", out.string()}, limits);
  EXPECT_FALSE(r.timed_out);
  EXPECT_EQ(r.status, 130) << r.err;
  EXPECT_NE(r.err.find("4e+09 robot-samples"), std::string::npos) << r.err;  // said up front
  EXPECT_NE(r.err.find("cotrack: interrupted"), std::string::npos) << r.err;
  EXPECT_LT(r.elapsed_s, 10.0);
  EXPECT_TRUE(entries(tmp.path()).empty());  // no folder, no staging folder
}

// Ctrl-C in a sweep: exit 130 after the row being written, the file holding only complete
// rows in run order (so --resume continues it), and a message saying how many.
TEST(ResourceBoundsCli, AnInterruptedSweepKeepsItsCompleteRowsAndSaysHowMany) {
  TempDir tmp;
  const fs::path csv = tmp.path() / "mc.csv";
  ChildLimits limits;
  limits.timeout_s = 60;
  limits.send_sigint_after_ms = 1500;
  // 10^6 paper runs from random initial states (about 1 ms each): far more than fit in 1.5 s.
  const ChildResult r = run_cotrack({"sweep", "--runs", "1000000", "--seed", "1", "--initial", "random:2", "--threads", "1",
                             "--out", csv.string()},
                            limits);
  EXPECT_FALSE(r.timed_out);
  ASSERT_EQ(r.status, 130) << r.err;
  const std::string text = cotrack::testing::slurp(csv);
  ASSERT_FALSE(text.empty());
  EXPECT_EQ(text.back(), '\n') << "the last row is complete";
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  ASSERT_GE(lines.size(), 2u) << "the header and at least one row";
  for (std::size_t i = 1; i < lines.size(); ++i)
    ASSERT_EQ(lines[i].substr(0, lines[i].find(',')), std::to_string(i - 1)) << "rows in run order";
  const std::size_t rows = lines.size() - 1;
  EXPECT_NE(r.err.find("sweep interrupted (Ctrl-C) after " + std::to_string(rows) + " of 1000000 runs"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("--resume continues"), std::string::npos) << r.err;
  EXPECT_LT(r.elapsed_s, 20.0);
}

TEST(ResourceBoundsCli, AFullDiskLeavesNoHalfWrittenRun) {
  TempDir tmp;
  const fs::path out = tmp.path() / "out";
  ChildLimits limits;
  limits.file_size_bytes = 256 << 10;  // the paper's run writes about 2.6 MB
  const ChildResult r = run_cotrack({"run", "--out", out.string()}, limits);
  EXPECT_EQ(r.signal, 0) << "killed by signal " << r.signal;  // SIGXFSZ is ignored: the write fails
  EXPECT_EQ(r.status, 2);
  // Named as the user knows it (out/...), not by the staging folder, which is gone.
  EXPECT_TRUE(one_line_with(r.err, {(out / "trajectory.csv").string() + ": --out: ", "write failed: File too large"}));
  EXPECT_TRUE(entries(tmp.path()).empty());
}

TEST(ResourceBoundsCli, AFullDiskLeavesNoHalfWrittenFleet) {
  TempDir tmp;
  const fs::path out = tmp.path() / "out";
  ChildLimits limits;
  limits.file_size_bytes = 64 << 10;
  const ChildResult r = run_cotrack({"fleet", "--record", "0,1,2,3,4", "--out", out.string()}, limits);
  EXPECT_EQ(r.signal, 0);
  EXPECT_EQ(r.status, 2);
  EXPECT_TRUE(one_line_with(r.err, {(out / "record.csv").string() + ": --out: ", "write failed: File too large"}));
  EXPECT_TRUE(entries(tmp.path()).empty());
}

TEST(ResourceBoundsCli, AFullDiskStopsASweepWithItsCompleteRows) {
  TempDir tmp;
  const fs::path out = tmp.path() / "mc.csv";
  ChildLimits limits;
  limits.file_size_bytes = 4 << 10;
  const ChildResult r = run_cotrack({"sweep", "--runs", "200", "--initial", "random:1", "--set", "simulation.t_final=2",
                             "--threads", "1", "--out", out.string()},
                            limits);
  EXPECT_EQ(r.signal, 0);
  EXPECT_EQ(r.status, 2);
  EXPECT_TRUE(one_line_with(r.err, {"mc.csv: --out: write failed: File too large", "--resume continues"}));
  EXPECT_LE(fs::file_size(out), 4u << 10);
  // --resume without the limit completes it: the rows kept were complete.
  const ChildResult resumed = run_cotrack({"sweep", "--runs", "200", "--initial", "random:1", "--set", "simulation.t_final=2",
                                   "--threads", "1", "--resume", "--out", out.string()});
  EXPECT_EQ(resumed.status, 0) << resumed.err;
  EXPECT_EQ(cotrack::testing::lines_of(cotrack::testing::slurp(out)).size(), 201u);
}

TEST(ResourceBoundsCli, AnUnwritableOutFolder) {
  TempDir tmp;
  std::ofstream(tmp.path() / "file") << "x";
  // Below a regular file nothing can be created (root ignores permission bits, not this).
  const fs::path out = tmp.path() / "file" / "out";
  const ChildResult r = run_cotrack({"run", "--out", out.string()});
  EXPECT_EQ(r.status, 2);
  EXPECT_TRUE(one_line_with(r.err, {out.string() + ": --out: ", "cannot write the output folder"}));
  EXPECT_EQ(entries(tmp.path()), std::vector<std::string>{"file"});
}

}  // namespace
